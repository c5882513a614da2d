#include "comparison/paired_statistics.h"
