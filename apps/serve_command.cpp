// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "apps/serve_command.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <mutex>
#include <optional>

#include "apps/json.h"
#include "apps/viewer_page.h"
#include "apps/viewer_state.h"
#include "apps/web_server.h"
#include "remap/region_map.h"

namespace serve_command {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler stores into it");

extern "C" void onStopSignal(int) { g_stop.store(true); }

// Rank 0: the viewer's latest state, written by the server's threads, taken by the frame loop.
class Mailbox {
 public:
  // A viewer's message; "" when taken, else why not. Only a message that says "preview": true
  // asks for a preview, so that the last message of a drag brings the full frame.
  std::string post(std::string_view message) {
    std::lock_guard lock(_mutex);
    pvr_app::ViewerState next = _state;
    next.preview = false;
    try {
      pvr_app::applyMessage(next, message);
    } catch (const pvr_app::ViewerMessageError& e) {
      return e.what();
    }
    _state = std::move(next);
    _pending = true;
    _wake.notify_one();
    return "";
  }
  // A new viewer: it gets the current state's full frame.
  void repost() {
    std::lock_guard lock(_mutex);
    _state.preview = false;
    _pending = true;
    _wake.notify_one();
  }
  pvr_app::ViewerState state() {
    std::lock_guard lock(_mutex);
    return _state;
  }
  // The next state to render, or nullopt once g_stop is set.
  std::optional<pvr_app::ViewerState> next() {
    std::unique_lock lock(_mutex);
    while (!_pending && !g_stop.load()) _wake.wait_for(lock, std::chrono::milliseconds(100));
    if (g_stop.load()) return std::nullopt;
    _pending = false;
    return _state;
  }

  explicit Mailbox(pvr_app::ViewerState start) : _state(std::move(start)) {}

 private:
  std::mutex _mutex;
  std::condition_variable _wake;
  pvr_app::ViewerState _state;
  bool _pending = false;
};

std::string jsonCurve(const std::vector<std::array<double, 2>>& curve) {
  std::string text = "[";
  for (size_t i = 0; i < curve.size(); ++i)
    text += (i ? ", [" : "[") + cli::jsonNumber(curve[i][0]) + ", " + cli::jsonNumber(curve[i][1]) + "]";
  return text + "]";
}

// What a viewer is told when it connects: the scene, the choices it has, the state it starts from.
std::string hello(const pipeline_command::Frames& s, const par::RemapPipeline& pipeline, int ranks,
                  const std::string& mesh_name, const pvr::TransferFunction& tf, const pvr_app::ViewerState& state) {
  std::string j = "{\"type\": \"hello\", \"mesh\": " + cli::jsonString(mesh_name) + ", \"ranks\": " + std::to_string(ranks);
  j += ", \"size\": [" + std::to_string(s.width) + ", " + std::to_string(s.height) + "]";
  j += ", \"range\": [" + cli::jsonNumber(pipeline.valueRange().min) + ", " + cli::jsonNumber(pipeline.valueRange().max) + "]";
  j += ", \"colormaps\": [";
  const std::vector<std::string> maps = pvr_app::viewerColormaps();
  for (size_t i = 0; i < maps.size(); ++i) j += (i ? ", " : "") + cli::jsonString(maps[i]);
  j += "], \"integrators\": [\"midpoint\", \"samples:4\", \"adaptive:1e-3\", \"adaptive:1e-4\", \"exact\"]";
  j += ", \"opacity\": " + jsonCurve(pvr_app::opacityCurve(tf, s.opacity_unit_distance));
  j += ", \"state\": " + pvr_app::encode(state) + "}";
  return j;
}

void appendBlock(std::vector<std::uint8_t>& message, const void* data, std::size_t size) {
  const auto n = static_cast<std::uint32_t>(size);
  for (int b = 0; b < 4; ++b) message.push_back(static_cast<std::uint8_t>(n >> (8 * b)));  // little-endian
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  message.insert(message.end(), bytes, bytes + size);
}

}  // namespace

int serve(const pipeline_command::Frames& s, const par::PipelineOptions& o, par::RemapPipeline& pipeline,
          const par::MpiSession& session, const pvr::TransferFunction& tf, const std::string& mesh_name) {
  const bool root = session.isRoot();
  pvr_app::ViewerState start;
  start.view = s.views.front();
  start.integrator = s.integrator.name();
  start.range = s.range;
  std::optional<Mailbox> mailbox;
  std::optional<pvr_app::WebServer> server;
  if (root) {
    mailbox.emplace(start);
    pvr_app::WebServer::Handlers handlers;
    handlers.hello = [&] { return hello(s, pipeline, session.size(), mesh_name, tf, mailbox->state()); };
    handlers.connected = [&] { mailbox->repost(); };
    handlers.message = [&](std::string_view text) { return mailbox->post(text); };
    server.emplace(s.serve_bind, *s.serve_port, std::string(pvr_app::viewerPage()), handlers);
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    std::cout << "pvr: serving " << mesh_name << " on " << session.size() << " rank(s) at http://" << s.serve_bind << ":"
              << server->port() << "/ (Ctrl-C ends)" << std::endl;
  } else {
    std::signal(SIGINT, SIG_IGN);  // rank 0 decides when every rank ends
  }
  const pvr::ValueRange data_range = pipeline.valueRange();
  for (size_t frame = 0;; ++frame) {
    std::string text;
    if (root) {
      const std::optional<pvr_app::ViewerState> next = mailbox->next();
      if (next) text = pvr_app::encode(*next);
    }
    par::broadcastText(session.comm(), text, /*idle_wait=*/true);
    if (text.empty()) break;  // the end
    pvr_app::ViewerState state;
    pvr_app::applyMessage(state, text);
    const pvr::TransferFunction frame_tf = pvr_app::viewerTransfer(state, tf, s.opacity_unit_distance);
    pvr::ViewAngles view = state.view;
    view.fov = s.views.front().fov;
    const int width = state.preview ? std::max(1, s.width / 2) : s.width;
    const int height = state.preview ? std::max(1, s.height / 2) : s.height;
    pvr::RenderOptions options;
    options.integrator = pvr::IntegratorSpec::parse(state.integrator);
    options.ert = s.ert;
    options.range = state.range.value_or(data_range);
    par::PipelineFrame f = pipeline.frame(view, width, height, frame_tf, options);
    if (!root) continue;
    std::string record = "{\"type\": \"frame\", \"seq\": " + std::to_string(state.seq) +
                         ", \"preview\": " + (state.preview ? "true" : "false") + ", ";
    // The integrator as --json names it (the viewer may spell it otherwise: "adaptive:1e-4").
    record += pipeline_command::frameFields({frame, view, width, height, options.integrator.name(), mesh_name, -1}, f, o,
                                            pipeline);
    record += "}";
    if (s.json) std::cout << record << std::endl;
    std::vector<std::uint8_t> message;
    appendBlock(message, record.data(), record.size());
    const std::vector<std::uint8_t> png = f.image.encodePng(s.background);
    appendBlock(message, png.data(), png.size());
    if (state.regions && !f.pixel_rank.empty()) {
      const std::vector<std::uint8_t> map = remap::regionMap(f.pixel_rank, width, height, pvr::Image()).encodePng();
      appendBlock(message, map.data(), map.size());
    } else {
      appendBlock(message, nullptr, 0);
    }
    server->sendLatest(std::move(message));
    pipeline.recycleImage(std::move(f.image));
  }
  if (root) std::cout << "pvr: stopped serving" << std::endl;
  return cli::kExitOk;
}

}  // namespace serve_command
