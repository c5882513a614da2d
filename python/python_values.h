#pragma once

// C++ results as Python values: JSON as dicts and lists, declared tables
// (record/table.h) as numpy arrays (float64 with NaN, int64, str), without
// text in between.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "avoidlab/record/table.h"

namespace avoidlab::python {

pybind11::object JsonToPython(const nlohmann::json& value);

// {name: numpy array} in column order: a real column float64 with NaN
// where a cell is empty, an integer column int64 (float64 with NaN when a
// cell is empty), a text column str.
pybind11::dict TableToPython(const Table& table);

}  // namespace avoidlab::python
