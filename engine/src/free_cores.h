#pragma once
// How many of the machine's cores no runnable thread is using at this moment, for the team
// chooser (team_chooser.h): with none free, a trial of more threads would only wait out the
// other processes' time slices at every barrier.

namespace silodem {

// The online cores less the runnable threads (the caller among them), from Linux's
// /proc/loadavg; -1 where that cannot be read (then the chooser runs its trials as before).
int freeCoresNow();

}  // namespace silodem
