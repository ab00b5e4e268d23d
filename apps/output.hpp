#pragma once
// Output files: written whole to a temporary file and renamed, so no half-written file is left.
#include <string>
#include <vector>

#include "marsatt/simulation.hpp"

namespace marsatt::app {

/// Writes text to path atomically; throws InputError naming the path when it cannot.
void write_file_atomically(const std::string& path, const std::string& text);

/// One line on stderr when a fixed-step run's step did not resolve the motion (the largest
/// rotation per step above kRk4StepRotationWarning): the numbers are then far less accurate
/// than usual. integrator: its name ("rk4", "erk", "splitting"), for the message.
void warn_if_unresolved(double max_step_rotation_rad, const std::string& integrator);

/// The time history as CSV (one row per recorded sample).
std::string history_csv(const SimulationResult& r);

/// Draws attitude, rates, torque and pointing error against time with the mode intervals
/// shaded, through gnuplot. Throws InputError when gnuplot is missing or fails.
void plot_history(const SimulationResult& r, const std::string& png_path, const std::string& title);

/// Throws InputError naming png_path when gnuplot is not installed (checked before a long run).
void require_gnuplot(const std::string& png_path);

/// text as a gnuplot single-quoted string (a quote inside written twice), for file names in scripts.
std::string gnuplot_quoted(const std::string& text);

/// Runs gnuplot on a script whose output is `png_path`, via a temporary PNG renamed on success.
/// `script` must contain the token @OUT@ where the output file name goes.
void run_gnuplot(const std::string& script, const std::string& png_path);

}  // namespace marsatt::app
