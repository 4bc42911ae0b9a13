// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The viewer's web server (civetweb, Debian's libcivetweb): one page at "/", one WebSocket at
// "/ws", nothing else. No document root is configured, so no path on disk is ever served, and
// every other URL is a 404. One viewer at a time: a second WebSocket is told so in one text
// message and closed, and may connect again once the first has left.
//
// civetweb runs its own threads; the callbacks below run on them. Text messages from the viewer
// over kMaxMessageBytes, binary ones and ones the callback rejects are logged (one line each, at
// most kMaxLogLines per connection) and ignored: the connection stays open.
//
// Frames go out from a thread of their own (sendLatest): the caller never waits for the network,
// and a frame not yet sent when a newer one comes is dropped, so a slow or stalled viewer gets
// the newest frame when it reads again, never a backlog. A write that cannot go on gives up after
// civetweb's request timeout (10 s).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

struct mg_context;
struct mg_connection;

namespace pvr_app {

class WebServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class WebServer {
 public:
  static constexpr std::size_t kMaxMessageBytes = 64 * 1024;
  static constexpr int kMaxLogLines = 20;

  struct Handlers {
    // A viewer has connected: the text to greet it with (sent before anything else).
    std::function<std::string()> hello;
    // Then: the viewer is ready for frames.
    std::function<void()> connected;
    // A text message from the viewer; returns an error to send back and log, or "" when accepted.
    std::function<std::string(std::string_view)> message;
  };

  // Listens on bind:port (port 0: any free port; port() says which). Throws WebServerError when
  // the address cannot be bound.
  WebServer(const std::string& bind, int port, std::string page, Handlers handlers);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const { return _port; }
  // Queues a binary message for the viewer, replacing one still queued; returns at once.
  void sendLatest(std::vector<std::uint8_t> message);
  // To the connected viewer now; false when there is none (the message is dropped).
  bool sendText(std::string_view text);

 private:
  static int onPage(mg_connection* conn, void* self);
  static int onConnect(const mg_connection* conn, void* self);
  static void onReady(mg_connection* conn, void* self);
  static int onData(mg_connection* conn, int flags, char* data, std::size_t size, void* self);
  static void onClose(const mg_connection* conn, void* self);
  bool send(int opcode, const void* data, std::size_t size);
  void log(const std::string& line);
  void sendQueued();  // the sender thread's loop


  std::string _page;
  Handlers _handlers;
  mg_context* _context = nullptr;
  int _port = 0;
  std::mutex _mutex;                  // guards _viewer and every write to it
  mg_connection* _viewer = nullptr;  // the one viewer, once its WebSocket is ready
  int _log_lines = 0;                 // lines logged for the current viewer
  std::mutex _queue_mutex;            // guards the three below
  std::condition_variable _queue_wake;
  std::optional<std::vector<std::uint8_t>> _queued;
  bool _stopping = false;
  std::thread _sender;
};

}  // namespace pvr_app
