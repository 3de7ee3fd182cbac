// slung-full runs every command itself (apps/slung/full_process.h).
#include "apps/slung/full_process.h"

namespace slung::cli {

void HandOffToFullProcess(int, char**) {}

}  // namespace slung::cli
