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
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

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
  // To the connected viewer; false when there is none (the message is dropped).
  bool sendBinary(std::span<const std::uint8_t> bytes);
  bool sendText(std::string_view text);

 private:
  static int onPage(mg_connection* conn, void* self);
  static int onConnect(const mg_connection* conn, void* self);
  static void onReady(mg_connection* conn, void* self);
  static int onData(mg_connection* conn, int flags, char* data, std::size_t size, void* self);
  static void onClose(const mg_connection* conn, void* self);
  bool send(int opcode, const void* data, std::size_t size);
  void log(const std::string& line);

  std::string _page;
  Handlers _handlers;
  mg_context* _context = nullptr;
  int _port = 0;
  std::mutex _mutex;                  // guards _viewer and every write to it
  mg_connection* _viewer = nullptr;  // the one viewer, once its WebSocket is ready
  int _log_lines = 0;                 // lines logged for the current viewer
};

}  // namespace pvr_app
