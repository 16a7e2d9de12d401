#include "server.h"

#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace sc::app::studio {

int serve(const StudioOptions& options, const std::function<void(const std::string&)>& ready) {
  // SIGINT and SIGTERM are waited for by one thread (sigwait), which stops the server; the
  // server's threads inherit the blocked mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  httplib::Server server;
  // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, with which a second studio
  // would bind the same port silently instead of saying that it is in use.
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server.set_payload_max_length(64u << 20);  // a scene or drawing; 64 MB is far past any
  server.set_file_extension_and_mimetype_mapping("wasm", "application/wasm");
  server.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
  server.set_default_headers({{"Cache-Control", "no-cache"}});
  if (!server.set_mount_point("/", options.assets.string())) {
    std::cerr << "superclothoid studio: the page's folder " << options.assets.string()
              << " does not exist (--assets)\n";
    return 2;
  }
  server.set_mount_point("/engine", options.engine.string());  // absent: the page says so

  server.Get("/api/info", [](const httplib::Request&, httplib::Response& res) {
    const nlohmann::json info{{"version", SUPERCLOTHOID_VERSION}, {"ffmpeg", ffmpegInstalled()}};
    res.set_content(info.dump(), "application/json");
  });
  server.Post("/api/import", [](const httplib::Request& req, httplib::Response& res) {
    const bool gust = !req.has_param("gust") || req.get_param_value("gust") != "0";
    const JobReply reply = importSvg(req.body, gust);
    res.status = reply.status;
    res.set_content(reply.body, reply.contentType);
  });
  // One render at a time: a job takes both cores for seconds.
  auto rendering = std::make_shared<std::mutex>();
  server.Post("/api/render", [&options, rendering](const httplib::Request& req,
                                                   httplib::Response& res) {
    std::unique_lock lock(*rendering, std::try_to_lock);
    JobReply reply = lock.owns_lock()
                         ? renderScene(req.body,
                                       req.has_param("format") ? req.get_param_value("format")
                                                               : std::string("mp4"),
                                       options)
                         : errorReply(429, "a render is already running: try again when it ends");
    res.status = reply.status;
    if (!reply.filename.empty())
      res.set_header("Content-Disposition", "attachment; filename=\"" + reply.filename + "\"");
    res.set_content(std::move(reply.body), reply.contentType);
  });

  int port = options.port;
  if (port == 0) {
    port = server.bind_to_any_port(options.host);
    if (port < 0) port = 0;
  } else if (!server.bind_to_port(options.host, port)) {
    port = 0;
  }
  if (port == 0) {
    std::cerr << "superclothoid studio: cannot listen on " << options.host << ":" << options.port
              << " (is the port in use? choose another with --port)\n";
    return 2;
  }
  std::atomic<bool> signalled{false};
  std::thread waiter([&server, &signalled, signals] {
    int which = 0;
    sigwait(&signals, &which);
    signalled = true;
    server.stop();
  });
  ready("http://" + options.host + ":" + std::to_string(port) + "/");
  server.listen_after_bind();
  // listen_after_bind returns after stop(); if it returned on its own, wake the waiter.
  if (!signalled) kill(getpid(), SIGTERM);
  waiter.join();
  return 0;
}

}  // namespace sc::app::studio
