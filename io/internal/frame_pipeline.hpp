#pragma once
// The frame queue shared by io/video.cpp's PNG sequences and the H.264 writer in the movie
// module (io/video_libav.cpp, loaded on demand): a bounded queue drained by worker threads.

#include <pthread.h>
#include <time.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "io/video.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::internal {

// CPU time of the calling thread, seconds.
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct QueuedFrame {
  std::int64_t index = 0;
  Image image;
};

// A bounded queue drained by worker threads. The first exception of a worker stops the pipeline
// and is rethrown to the producer by the next Push() or by Drain().
class Pipeline {
 public:
  using Consumer = std::function<void(QueuedFrame&)>;

  Pipeline(int threads, std::size_t capacity, Consumer consume, const char* name)
      : capacity_(capacity), consume_(std::move(consume)) {
    for (int i = 0; i < threads; ++i)
      threads_.emplace_back([this, name] {
        pthread_setname_np(pthread_self(), name);  // so profiles and benchmarks can tell it
        Run();
      });
  }
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Abandons queued frames and waits for the workers to finish the ones they hold.
  ~Pipeline() {
    {
      std::lock_guard lock(mutex_);
      cancelled_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
    Join();
  }

  void Push(QueuedFrame frame) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [this] { return queue_.size() < capacity_ || cancelled_; });
    if (error_) std::rethrow_exception(error_);
    CRASHREEL_ASSERT(!cancelled_ && !closed_);
    queue_.push_back(std::move(frame));
    lock.unlock();
    not_empty_.notify_one();
  }

  // A frame a worker is done with (its pixels are stale), or an empty image: drawing over it
  // spares a fresh buffer's zeroing (3.7 MB at 720p) each frame.
  Image TakeSpare() {
    std::lock_guard lock(mutex_);
    if (spares_.empty()) return {};
    Image spare = std::move(spares_.back());
    spares_.pop_back();
    return spare;
  }

  // Lets the workers finish every queued frame, joins them, rethrows the first worker error.
  void Drain() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    not_empty_.notify_all();
    Join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Run() {
    for (;;) {
      std::unique_lock lock(mutex_);
      not_empty_.wait(lock, [this] { return !queue_.empty() || closed_ || cancelled_; });
      if (cancelled_ || queue_.empty()) return;
      QueuedFrame frame = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      not_full_.notify_one();
      try {
        consume_(frame);
        // The frame's memory, kept for the producer's next frame (TakeSpare).
        lock.lock();
        if (spares_.size() < capacity_ + threads_.size()) spares_.push_back(std::move(frame.image));
        lock.unlock();
      } catch (...) {
        lock.lock();
        if (!error_) error_ = std::current_exception();
        cancelled_ = true;
        queue_.clear();
        lock.unlock();
        not_empty_.notify_all();
        not_full_.notify_all();
        return;
      }
    }
  }

  void Join() {
    for (auto& thread : threads_)
      if (thread.joinable()) thread.join();
  }

  std::mutex mutex_;
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  std::deque<QueuedFrame> queue_;
  std::vector<Image> spares_;
  std::size_t capacity_;
  bool closed_ = false;
  bool cancelled_ = false;
  std::exception_ptr error_;
  Consumer consume_;
  std::vector<std::thread> threads_;  // last: started after everything above exists
};

inline void CheckFrame(const Image& frame, const VideoSettings& settings) {
  CRASHREEL_ASSERT(frame.width == settings.width && frame.height == settings.height &&
                   frame.rgba.size() == static_cast<std::size_t>(frame.width) * frame.height * 4);
}

}  // namespace crashreel::internal
