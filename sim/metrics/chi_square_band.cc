#include "sim/metrics/chi_square_band.h"
