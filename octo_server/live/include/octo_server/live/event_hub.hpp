#pragma once
// The server-sent event stream of GET /events: every connected browser has a bounded queue of
// formatted events. Publishing never waits for a browser: a client whose queue is full is marked
// slow and dropped (its connection closed), and counted.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

namespace omni {

inline constexpr std::size_t kEventMaxClients = 16;  // more are refused with 503
inline constexpr std::size_t kEventMaxQueued = 64;   // events waiting for one client

class EventHub {
 public:
  class Client;

  EventHub(std::size_t max_clients = kEventMaxClients, std::size_t max_queued = kEventMaxQueued);

  // A new client, or nullptr when max_clients are connected (counted as refused) or the hub is closed.
  std::shared_ptr<Client> subscribe();
  // Forgets the client (its connection ended); counted as disconnected unless it was dropped as slow.
  void unsubscribe(const std::shared_ptr<Client>& client);
  // Queues "event: NAME\ndata: DATA\n\n" for every client (`data` is one line, e.g. compact JSON).
  // Never blocks on a client; a client with max_queued events waiting is dropped instead.
  void publish(const std::string& name, const std::string& data);
  // Queues an event for one client only (its greeting), under the same limit.
  void send(Client& client, const std::string& name, const std::string& data);
  // The client's queued events as one string, waiting up to `timeout` for one: "" after the
  // timeout, nullopt when the client must go (dropped as slow, or the hub closed).
  std::optional<std::string> next(Client& client, std::chrono::milliseconds timeout);
  // Ends every stream (next() returns nullopt) and refuses new clients.
  void close();

  std::size_t clients() const;
  // {"clients", "max_clients", "connected_total", "dropped_slow", "disconnected", "refused",
  //  "events_published"}
  nlohmann::json stats() const;

 private:
  bool push(Client& client, const std::string& event);  // false: the client was dropped

  const std::size_t max_clients_, max_queued_;
  mutable std::mutex mutex_;
  std::set<std::shared_ptr<Client>> clients_;
  bool closed_ = false;
  long connected_total_ = 0, dropped_slow_ = 0, disconnected_ = 0, refused_ = 0, published_ = 0;
};

class EventHub::Client {
 private:
  friend class EventHub;
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::string> queue;
  bool dropped = false;  // its queue overflowed
  bool closed = false;   // the hub closed
};

}  // namespace omni
