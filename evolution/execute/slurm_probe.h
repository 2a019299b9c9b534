// The check a Slurm run makes before its first generation: a one-task job
// (same partition, account and extra options as the trainings) that runs
// this revolvec binary on a node and writes its version, a checksum of the
// binary and the node's name into RUN/slurm/. It catches, in seconds rather
// than after a generation of failed trainings, a run directory the nodes do
// not share, a revolvec that is missing or a different build on the nodes,
// and a partition or account sbatch rejects.
//
// If the probe is still queued after executor.probe_timeout_seconds, it is
// cancelled and the run goes on with a warning (a busy cluster should not
// stop a run; a task that cannot write then fails with a message saying so).
#pragma once

#include <string>

namespace rv::evo {

struct SlurmSettings;

// Throws std::runtime_error saying what is wrong and how to fix it; returns
// a line for the user on success.
std::string run_probe(const SlurmSettings& settings, const std::string& work_dir);

}  // namespace rv::evo
