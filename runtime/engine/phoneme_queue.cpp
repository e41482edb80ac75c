#include "runtime/engine/phoneme_queue.h"

#include "runtime/engine/bounded_queue_impl.h"

namespace jali::engine {

template class BoundedQueue<TimedPhoneme>;

}  // namespace jali::engine
