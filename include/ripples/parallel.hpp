// Work shared by threads that pull items from one counter: the result does not depend on how
// many threads run, so a thread the system refuses to start (address-space or process limits)
// only costs speed, never the run.
#pragma once

#include <system_error>
#include <thread>
#include <vector>

namespace ripples {

// Runs worker() on up to `threads` threads (the caller's included) and returns when all are done.
template <class Worker>
void run_on_threads(int threads, Worker&& worker) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error&) {
            break;  // the threads started so far, and this one, do the work
        }
    }
    worker();
    for (auto& t : pool) t.join();
}

}  // namespace ripples
