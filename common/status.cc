#include "avoidlab/common/status.h"
