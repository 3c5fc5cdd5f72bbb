// The extension module talus._talus; the package talus (python/talus/__init__.py) re-exports it.
#include "bindings.hpp"
#include "core/version.hpp"

PYBIND11_MODULE(_talus, m) {
  using namespace talus::python;
  m.doc() = "Talus: 3D discrete element analysis of fractured rock masses (C++ core of the talus package).";
  m.attr("__version__") = talus::kVersion;
  register_errors(m);
  bind_io(m);
  bind_blocks(m);
  bind_engine(m);
  bind_flow(m);
  bind_app(m);
}
