// SPDX-License-Identifier: MIT
// Umbrella header of the micro-mechanics analysis library (namespace dda::analysis).
// Every function reads a plain Snapshot (or plain arrays) and never the engine; CGAL and
// GSL stay inside the library's sources.
#pragma once

#include "dda/analysis/force_balance.h"
#include "dda/analysis/local_strain.h"
#include "dda/analysis/macro.h"
#include "dda/analysis/neighbours.h"
#include "dda/analysis/packing.h"
#include "dda/analysis/rotation.h"
#include "dda/analysis/run_reader.h"
#include "dda/analysis/shear_band.h"
#include "dda/analysis/snapshot.h"
#include "dda/analysis/voronoi_porosity.h"
