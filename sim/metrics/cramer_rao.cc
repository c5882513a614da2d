#include "sim/metrics/cramer_rao.h"
