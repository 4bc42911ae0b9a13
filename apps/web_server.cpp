// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/web_server.h"

#include <civetweb.h>

#include <iostream>

#include <nlohmann/json.hpp>

namespace pvr_app {
namespace {

constexpr int kOpcodeMask = 0x0f;

}  // namespace

WebServer::WebServer(const std::string& bind, int port, std::string page, Handlers handlers)
    : _page(std::move(page)), _handlers(std::move(handlers)) {
  static const unsigned features = mg_init_library(0);
  (void)features;
  const std::string listen = bind + ":" + std::to_string(port);
  // No document_root: civetweb then serves only the handlers registered below. Pings keep an idle
  // viewer's connection open and find out when a viewer has gone without closing it.
  const char* options[] = {"listening_ports", listen.c_str(), "num_threads", "4", "enable_websocket_ping_pong", "yes",
                           "websocket_timeout_ms", "10000", "request_timeout_ms", "10000", nullptr};
  mg_callbacks callbacks{};
  // civetweb's own log lines (a client that resets its connection, ...) are not the user's concern.
  callbacks.log_message = [](const mg_connection*, const char*) { return 1; };
  mg_init_data init{&callbacks, this, options};
  char error_text[256] = "";
  mg_error_data error{nullptr, error_text, sizeof error_text};
  _context = mg_start2(&init, &error);
  if (!_context)
    throw WebServerError("--serve: cannot listen on " + listen + (error_text[0] ? std::string(": ") + error_text : ""));
  mg_server_port ports[4] = {};
  if (mg_get_server_ports(_context, 4, ports) < 1) {
    mg_stop(_context);
    throw WebServerError("--serve: cannot find the port of " + listen);
  }
  _port = ports[0].port;
  mg_set_request_handler(_context, "/$", onPage, this);
  mg_set_websocket_handler(_context, "/ws", onConnect, onReady, onData, onClose, this);
  _sender = std::thread([this] { sendQueued(); });
}

WebServer::~WebServer() {
  {
    std::lock_guard lock(_queue_mutex);
    _stopping = true;
  }
  _queue_wake.notify_one();
  _sender.join();
  mg_stop(_context);
}

void WebServer::sendLatest(std::vector<std::uint8_t> message) {
  {
    std::lock_guard lock(_queue_mutex);
    _queued = std::move(message);
  }
  _queue_wake.notify_one();
}

void WebServer::sendQueued() {
  for (;;) {
    std::vector<std::uint8_t> message;
    {
      std::unique_lock lock(_queue_mutex);
      _queue_wake.wait(lock, [this] { return _stopping || _queued; });
      if (_stopping) return;
      message = std::move(*_queued);
      _queued.reset();
    }
    send(MG_WEBSOCKET_OPCODE_BINARY, message.data(), message.size());
  }
}

int WebServer::onPage(mg_connection* conn, void* self) {
  const std::string& page = static_cast<WebServer*>(self)->_page;
  mg_printf(conn,
            "HTTP/1.1 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nConnection: close\r\n\r\n",
            page.size());
  mg_write(conn, page.data(), page.size());
  return 200;
}

int WebServer::onConnect(const mg_connection*, void*) { return 0; }  // accepted; onReady decides

void WebServer::onReady(mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  {
    std::lock_guard lock(self->_mutex);
    if (self->_viewer) {
      static const char busy[] =
          R"({"type": "error", "message": "another viewer is connected: pvr --serve serves one viewer at a time"})";
      mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, busy, sizeof busy - 1);
      mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, "", 0);
      return;
    }
    self->_viewer = conn;
    self->_log_lines = 0;
  }
  const std::string hello = self->_handlers.hello ? self->_handlers.hello() : std::string();
  if (!hello.empty()) self->sendText(hello);
  if (self->_handlers.connected) self->_handlers.connected();
}

int WebServer::onData(mg_connection* conn, int flags, char* data, std::size_t size, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  {
    std::lock_guard lock(self->_mutex);
    if (conn != self->_viewer) return 0;  // a refused second viewer: close it
  }
  const int opcode = flags & kOpcodeMask;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return 1;
  if (opcode != MG_WEBSOCKET_OPCODE_TEXT) {
    self->log("ignored a non-text message (opcode " + std::to_string(opcode) + ")");
    return 1;
  }
  if (size > kMaxMessageBytes) {
    self->log("ignored a message of " + std::to_string(size) + " bytes (at most " + std::to_string(kMaxMessageBytes) +
              ")");
    return 1;
  }
  const std::string error = self->_handlers.message ? self->_handlers.message(std::string_view(data, size)) : "";
  if (!error.empty()) {
    self->log("ignored a message: " + error);
    const nlohmann::json reply = {{"type", "error"}, {"message", error}};
    self->sendText(reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  return 1;
}

void WebServer::onClose(const mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  std::lock_guard lock(self->_mutex);
  if (conn == self->_viewer) self->_viewer = nullptr;
}

bool WebServer::send(int opcode, const void* data, std::size_t size) {
  std::lock_guard lock(_mutex);
  if (!_viewer) return false;
  return mg_websocket_write(_viewer, opcode, static_cast<const char*>(data), size) > 0;
}

bool WebServer::sendText(std::string_view text) { return send(MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size()); }

void WebServer::log(const std::string& line) {
  std::lock_guard lock(_mutex);
  if (_log_lines > kMaxLogLines) return;
  if (++_log_lines > kMaxLogLines)
    std::cerr << "pvr: serve: more messages ignored; not logged until the viewer reconnects\n";
  else
    std::cerr << "pvr: serve: " << line << "\n";
}

}  // namespace pvr_app
