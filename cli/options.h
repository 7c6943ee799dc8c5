// SPDX-License-Identifier: MIT
// The option parsing every subcommand shares: the subcommand's options and its positional ones.
#pragma once
#include <boost/program_options.hpp>
#include <iostream>
#include <string>
#include <vector>

namespace dda::cli {

// Parses `args` into `vm` and runs the options' notifiers. Returns false when --help was asked
// (the options' help is then printed); po::error on a bad argument.
inline bool parse_options(const std::vector<std::string>& args, const boost::program_options::options_description& opt,
                          const boost::program_options::positional_options_description& positional,
                          boost::program_options::variables_map& vm) {
  namespace po = boost::program_options;
  po::store(po::command_line_parser(args).options(opt).positional(positional).run(), vm);
  if (vm.count("help")) {
    std::cout << opt << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}

}  // namespace dda::cli
