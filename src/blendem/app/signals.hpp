#pragma once
// SIGINT and SIGTERM ask the run to stop at the end of the current step with a
// checkpoint; a second SIGINT ends the process at once.

namespace blendem {

void install_stop_handlers();
bool stop_requested();
int stop_signal();  // the signal that asked, or 0

}  // namespace blendem
