// The programs a command starts (gnuplot for the plots, valgrind for `bench cerebellum
// --callgrind`), run with an argument vector and never through a shell: no path, however it is
// spelt (a quote, a space, `$(...)`, a newline), is ever parsed as a command. Off-RT.
#pragma once

#include <string>
#include <vector>

namespace purkinje::app {

// Whether `name` is an executable file in a folder of $PATH (as posix_spawnp finds it).
bool program_on_path(const std::string& name);

// Runs argv[0] (looked up in $PATH) with `argv`, in the folder `dir` ("" the current one), its
// stdin from /dev/null and its stdout and stderr into `log` (relative to `dir`; "/dev/null" to
// drop them), and waits. Returns its exit code, -1 when it could not start or a signal ended it.
int run_program(const std::vector<std::string>& argv, const std::string& dir, const std::string& log);

bool gnuplot_available();

// `gnuplot <script>` in `dir`, whose paths the script's are relative to; output into `log`.
// True when gnuplot exits 0.
bool run_gnuplot(const std::string& dir, const std::string& script, const std::string& log);

// A name as a gnuplot string literal: single quotes, a quote in it doubled (gnuplot's own rule).
// For the names the program makes (stage folders, data files): no newline ever sits in one.
std::string gnuplot_quoted(const std::string& name);

}  // namespace purkinje::app
