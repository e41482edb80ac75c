#include "runtime/engine/control_queue.h"

#include "runtime/engine/bounded_queue_impl.h"

namespace jali::engine {

template class BoundedQueue<StreamControl>;

}  // namespace jali::engine
