#!/usr/bin/env python3
"""The installed headers: the public entry points and every header they
include (followed transitively), one path per line, relative to the
source root. CMake installs this list; the install test checks that each
installed header compiles on its own against the installed tree.

  scripts/public_headers.py [--roots]
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# The surface a plug-in author or a program that links avoidlab uses: the
# estimator seam, its options and fields, registration, the config, the
# study entry points, the command line as a function, the conformance suite.
ROOTS = [
    "common/fields.h",
    "common/status.h",
    "estimators/estimator.h",
    "estimators/estimator_options.h",
    "estimators/options_section.h",
    "estimators/estimator_registry.h",
    "estimators/batch_smoother_options.h",
    "estimators/cartesian_ekf_options.h",
    "estimators/ukf_options.h",
    "config/config.h",
    "config/config_io.h",
    "study/monte_carlo.h",
    "study/study.h",
    "apps/command_line.h",
    "testing/estimator_conformance.h",
]
INCLUDE = re.compile(r'#include "avoidlab/([^"]+)"')


def closure(roots):
    seen, stack = set(), list(roots)
    while stack:
        header = stack.pop()
        if header in seen:
            continue
        seen.add(header)
        stack.extend(INCLUDE.findall((ROOT / header).read_text()))
    return sorted(seen)


if __name__ == "__main__":
    print("\n".join(ROOTS if "--roots" in sys.argv else closure(ROOTS)))
