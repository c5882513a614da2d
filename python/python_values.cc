#include "avoidlab/python/python_values.h"

#include <pybind11/numpy.h>

namespace py = pybind11;

namespace avoidlab::python {

py::object JsonToPython(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, item] : value.items()) {
        d[py::str(key)] = JsonToPython(item);
      }
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& item : value) l.append(JsonToPython(item));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    default:
      return py::none();  // null (a number that was not finite)
  }
}

py::dict ColumnsToPython(const std::vector<TypedColumn>& columns) {
  py::dict d;
  for (const TypedColumn& c : columns) {
    switch (c.kind) {
      case TypedColumn::Kind::kReal:
        d[py::str(c.name)] = py::array_t<double>(
            static_cast<py::ssize_t>(c.reals.size()), c.reals.data());
        break;
      case TypedColumn::Kind::kInteger:
        d[py::str(c.name)] = py::array_t<long long>(
            static_cast<py::ssize_t>(c.integers.size()), c.integers.data());
        break;
      case TypedColumn::Kind::kText: {
        py::list texts;
        for (const std::string& t : c.texts) texts.append(py::str(t));
        d[py::str(c.name)] = py::module_::import("numpy").attr("array")(
            texts,
            py::arg("dtype") = py::module_::import("builtins").attr("object"));
        break;
      }
    }
  }
  return d;
}

}  // namespace avoidlab::python
