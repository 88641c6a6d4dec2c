// The Python module molecube._molecube (python/molecube/ wraps it): one
// Bind function per concern, each in its own file, all called from
// module.cc. The module links the same libraries as the programs, so a
// fitness computed here is molecube-sim's bit for bit.
#pragma once

#include <filesystem>

#include <pybind11/pybind11.h>

namespace molecube::python {

// A file the caller names must be there: FileNotFoundError (the OS's
// error, not the file's contents') naming it otherwise.
void RequireFile(const std::filesystem::path& path);

// Genome: its formats (JSON, text, protobuf bytes), random creatures, validity.
void BindGenome(pybind11::module_& m);
// SimConfig and ExperimentConfig: text files, strings and dicts, checked.
void BindConfigs(pybind11::module_& m);
// Creature files, simulate() and evaluate_many().
void BindSimulate(pybind11::module_& m);
// CreatureEnv's engine: a trial stepped a control tick at a time.
void BindEnv(pybind11::module_& m);
// A MAP-Elites run's archive, rebuilt from run.db (Run.archive()).
void BindArchive(pybind11::module_& m);

}  // namespace molecube::python
