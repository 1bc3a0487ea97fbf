// The gouge command-line program: subcommands info, run (and later analyze, sweep).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "gouge/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gouge: 2D FDEM simulator of sheared granular fault gouge"};
  app.set_version_flag("--version", std::string("gouge ") + gouge::version_string);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
