#include "python/bindings/bindings.h"
#include <pybind11/pybind11.h>

#include "common/input_error.h"

void molecube::python::RequireFile(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    const std::string message = path.string() + ": no such file";
    PyErr_SetString(PyExc_FileNotFoundError, message.c_str());
    throw pybind11::error_already_set();
  }
}

namespace {

// Bad input (a genome, a config, a file's contents) is InputError in C++,
// whose message names what was wrong and where: ValueError in Python.
// pybind11 hands a translator the exception by value.
void TranslateInputError(std::exception_ptr error) {  // NOLINT(performance-unnecessary-value-param)
  try {
    if (error)
      std::rethrow_exception(error);
  } catch (const molecube::InputError& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  }
}

}  // namespace

PYBIND11_MODULE(_molecube, m) {
  m.doc() = "molecube-evo's simulator and formats (use the molecube package, not this module)";
  pybind11::register_exception_translator(&TranslateInputError);
  molecube::python::BindGenome(m);
  molecube::python::BindConfigs(m);
  molecube::python::BindSimulate(m);
  molecube::python::BindEnv(m);
  molecube::python::BindArchive(m);
}
