#pragma once
// The process's one set of analysis tables (analysis::TableInterner): equal tables, by their
// bytes, come back as one shared copy, whichever stream built them first. Every VoicePipeline
// uses it, so a worker's hundreds of streams read one Kaiser window, one set of filter taps and
// one band mask. Construction time only: it takes a lock (control threads may build pipelines
// at once); the tables it holds live until exit.
#include "analysis/shared_table.h"

namespace jali {

analysis::TableInterner& shared_analysis_tables();

}  // namespace jali
