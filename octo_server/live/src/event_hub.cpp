#include "octo_server/live/event_hub.hpp"

namespace omni {

EventHub::EventHub(std::size_t max_clients, std::size_t max_queued)
    : max_clients_(max_clients), max_queued_(max_queued) {}

std::shared_ptr<EventHub::Client> EventHub::subscribe() {
  std::lock_guard lock(mutex_);
  if (closed_ || clients_.size() >= max_clients_) {
    ++refused_;
    return nullptr;
  }
  auto client = std::make_shared<Client>();
  clients_.insert(client);
  ++connected_total_;
  return client;
}

void EventHub::unsubscribe(const std::shared_ptr<Client>& client) {
  std::lock_guard lock(mutex_);
  if (!clients_.erase(client)) return;
  std::lock_guard client_lock(client->mutex);
  if (!client->dropped && !client->closed) ++disconnected_;
}

bool EventHub::push(Client& client, const std::string& event) {
  std::lock_guard lock(client.mutex);
  if (client.dropped) return false;
  if (client.queue.size() >= max_queued_) {
    client.dropped = true;
    client.queue.clear();
    client.cv.notify_all();
    return false;
  }
  client.queue.push_back(event);
  client.cv.notify_all();
  return true;
}

void EventHub::publish(const std::string& name, const std::string& data) {
  const std::string event = "event: " + name + "\ndata: " + data + "\n\n";
  std::lock_guard lock(mutex_);
  ++published_;
  for (const auto& client : clients_) {
    bool was_dropped;
    {
      std::lock_guard client_lock(client->mutex);
      was_dropped = client->dropped;
    }
    if (!push(*client, event) && !was_dropped) ++dropped_slow_;
  }
}

void EventHub::send(Client& client, const std::string& name, const std::string& data) {
  bool was_dropped;
  {
    std::lock_guard client_lock(client.mutex);
    was_dropped = client.dropped;
  }
  if (!push(client, "event: " + name + "\ndata: " + data + "\n\n") && !was_dropped) {
    std::lock_guard lock(mutex_);
    ++dropped_slow_;
  }
}

std::optional<std::string> EventHub::next(Client& client, std::chrono::milliseconds timeout) {
  std::unique_lock lock(client.mutex);
  client.cv.wait_for(lock, timeout, [&] { return client.dropped || client.closed || !client.queue.empty(); });
  if (client.dropped || client.closed) return std::nullopt;
  std::string out;
  for (const std::string& e : client.queue) out += e;
  client.queue.clear();
  return out;
}

void EventHub::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  for (const auto& client : clients_) {
    std::lock_guard client_lock(client->mutex);
    client->closed = true;
    client->cv.notify_all();
  }
}

std::size_t EventHub::clients() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

nlohmann::json EventHub::stats() const {
  std::lock_guard lock(mutex_);
  return {{"clients", clients_.size()},    {"max_clients", max_clients_},   {"connected_total", connected_total_},
          {"dropped_slow", dropped_slow_}, {"disconnected", disconnected_}, {"refused", refused_},
          {"events_published", published_}};
}

}  // namespace omni
