// SPDX-License-Identifier: MIT
// libdda umbrella header: 2D Discontinuous Deformation Analysis (Shi & Goodman).
#pragma once
#include "dda/errors.h"
#include "dda/geometry.h"
#include "dda/scene.h"
#include "dda/types.h"
#include "dda/world.h"
