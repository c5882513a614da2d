#include "avoidlab/python/python_values.h"

#include <pybind11/numpy.h>

#include <cmath>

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

py::dict TableToPython(const Table& table) {
  py::dict d;
  const std::vector<TableColumn>& columns = table.schema().columns;
  const py::object object_dtype =
      py::module_::import("builtins").attr("object");
  const py::object numpy_array = py::module_::import("numpy").attr("array");
  std::size_t numeric = 0, text = 0;
  const std::size_t width = table.numeric_columns().size();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].type == CellType::kText) {
      py::list cells;
      for (const std::string& t : table.texts()[text]) cells.append(py::str(t));
      d[py::str(columns[c].name)] =
          numpy_array(cells, py::arg("dtype") = object_dtype);
      ++text;
      continue;
    }
    bool any_empty = false;
    for (std::size_t r = 0; r < table.rows(); ++r) {
      any_empty = any_empty || table.IsEmpty(r, c);
    }
    const auto rows = static_cast<py::ssize_t>(table.rows());
    if (columns[c].type == CellType::kInteger && !any_empty) {
      py::array_t<long long> a(rows);
      for (py::ssize_t r = 0; r < rows; ++r) {
        a.mutable_at(r) = std::llround(
            table.numbers()[static_cast<std::size_t>(r) * width + numeric]);
      }
      d[py::str(columns[c].name)] = a;
    } else {
      py::array_t<double> a(rows);
      for (py::ssize_t r = 0; r < rows; ++r) {
        a.mutable_at(r) =
            table.numbers()[static_cast<std::size_t>(r) * width + numeric];
      }
      d[py::str(columns[c].name)] = a;
    }
    ++numeric;
  }
  return d;
}

}  // namespace avoidlab::python
