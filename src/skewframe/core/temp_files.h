// The temporary files the library holds at a time (e.g. the private copy of a .msh that
// gmsh reads), so that a process ending on a signal can remove them: the CLI's
// interrupt path does (cli/run_control.h). Thread-safe.
#pragma once
#include <string>
#include <vector>

namespace skewframe {

void register_temp_file(const std::string& path);
void unregister_temp_file(const std::string& path);
std::vector<std::string> temp_files();

}  // namespace skewframe
