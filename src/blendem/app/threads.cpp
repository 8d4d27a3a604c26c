#include <omp.h>

#include "blendem/app/commands.hpp"

namespace blendem {

int apply_thread_count(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
  return omp_get_max_threads();
}

}  // namespace blendem
