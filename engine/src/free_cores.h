#pragma once
// How many of the machine's cores neither another process nor this one's stepping thread is
// using at this moment, for the team chooser (team_chooser.h): with none free, a trial of more
// threads would only wait out the other processes' time slices at every barrier.

namespace silodem {

// The online cores, less the threads of other processes that are runnable now, less one for
// the caller, from Linux's /proc (loadavg, and this process's own tasks); -1 where that cannot
// be read (then the chooser runs its trials as before). Host-wide: in a container that limits
// its cores it says too little, which the chooser's escape covers (team_chooser.h).
int freeCoresNow();

}  // namespace silodem
