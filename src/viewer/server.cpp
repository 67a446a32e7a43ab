// The live viewer's server: the page's files from memory, /api/ answered by the owner, the
// WebSocket stream with one sender thread and latest-wins slots per page (server.hpp).
#include "videt/viewer/server.hpp"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "videt/error.hpp"

namespace videt::viewer {
namespace {

namespace fs = std::filesystem;

// The page's files: the URL path, the file under the assets folder, its content type.
struct AssetFile {
    const char* url;
    const char* file;
    const char* type;
};
constexpr AssetFile kAssets[] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/index.html", "index.html", "text/html; charset=utf-8"},
    {"/viewer.js", "viewer.js", "text/javascript; charset=utf-8"},
    {"/viewer.css", "viewer.css", "text/css; charset=utf-8"},
    {"/three.min.js", "three.min.js", "text/javascript; charset=utf-8"},
    {"/OrbitControls.js", "OrbitControls.js", "text/javascript; charset=utf-8"},
};

// Haptic messages a page may have waiting before the oldest is dropped, and how old a waiting
// one may grow before it is dropped unsent (a page that falls behind sees the present, not the past).
constexpr std::size_t kMaxQueuedHaptic = 16;
constexpr auto kMaxHapticAge = std::chrono::milliseconds(250);
constexpr std::size_t kMaxQueuedReplies = 8;
// Frames a page that acknowledges them ({"type":"ack"}) may have unacknowledged in flight.
constexpr int kMaxFramesInFlight = 2;
constexpr std::string_view kAck = R"({"type":"ack"})";

std::string read_whole(const fs::path& path, const std::string& option) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(option + ": the viewer's page file " + path.string() + " cannot be read (is videt installed whole?)");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Whether this process could listen on address:port (so that a failure names its cause);
// empty when it could.
std::string listen_problem(const std::string& address, int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return std::string("no socket: ") + std::strerror(errno);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, address.c_str(), &a.sin_addr);
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    std::string problem;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        const int e = errno;
        if (e == EADDRINUSE) problem = "port " + std::to_string(port) + " is in use";
        else if (e == EADDRNOTAVAIL) problem = "address " + address + " is not one of this machine's";
        else if (e == EACCES) problem = "no permission to listen on port " + std::to_string(port);
        else problem = std::string("cannot listen there: ") + std::strerror(e);
    }
    ::close(fd);
    return problem;
}

}  // namespace

std::pair<std::string, int> parse_listen_address(const std::string& text, const std::string& option) {
    const auto colon = text.rfind(':');
    std::string address = colon == std::string::npos ? "127.0.0.1" : text.substr(0, colon);
    const std::string port_text = colon == std::string::npos ? text : text.substr(colon + 1);
    if (address == "localhost") address = "127.0.0.1";
    in_addr parsed{};
    if (address.empty() || ::inet_pton(AF_INET, address.c_str(), &parsed) != 1)
        throw Error(option + " " + text + ": expected [ADDR:]PORT with ADDR an IPv4 address, e.g. 127.0.0.1:8080");
    int port = -1;
    std::size_t used = 0;
    try {
        port = std::stoi(port_text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (port_text.empty() || used != port_text.size() || port < 0 || port > 65535)
        throw Error(option + " " + text + ": the port must be a number in [0, 65535] (0: any free port)");
    return {address, port};
}

void lower_thread_priority() {
    ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);  // best effort
}

std::string viewer_assets_dir() {
    if (const char* env = std::getenv("VIDET_VIEWER_DIR"); env && *env) return env;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        for (const fs::path& candidate : {exe.parent_path() / "share/videt/viewer", exe.parent_path().parent_path() / "share/videt/viewer"})
            if (fs::is_regular_file(candidate / "index.html", ec)) return candidate.string();
    }
    return (exe.parent_path() / "share/videt/viewer").string();
}

// A connected page: its latest-wins slots, its queues and the thread that sends them.
struct ViewerServer::Client {
    std::uint64_t id = 0;
    mg_connection* connection = nullptr;
    ViewerServer* server = nullptr;
    std::mutex mutex;
    std::condition_variable wake;
    std::array<Message, kMessageKinds> latest{};  // hello, frame, metrics, replay: the newest wins
    std::deque<std::pair<std::chrono::steady_clock::time_point, Message>> haptic;
    std::deque<Message> replies;
    bool closing = false;
    // Flow control: once a page acknowledges frames, at most kMaxFramesInFlight go unacknowledged;
    // newer ones replace the one waiting (a page that draws slowly gets the newest, not a backlog).
    bool acknowledges = false;
    int frames_in_flight = 0;
    std::int64_t stale_haptic = 0;  // dropped unsent for their age
    std::thread sender;

    // Returns whether a message waiting in that slot was replaced (dropped).
    bool offer(MessageKind kind, const Message& m) {
        bool dropped = false;
        {
            const std::lock_guard lock(mutex);
            if (closing) return false;
            if (kind == MessageKind::haptic || kind == MessageKind::rejected) {
                if (kind == MessageKind::haptic) {
                    if (haptic.size() >= kMaxQueuedHaptic) {
                        haptic.pop_front();
                        dropped = true;
                    }
                    haptic.emplace_back(std::chrono::steady_clock::now(), m);
                } else {
                    if (replies.size() >= kMaxQueuedReplies) {
                        replies.pop_front();
                        dropped = true;
                    }
                    replies.push_back(m);
                }
            } else {
                Message& slot = latest[static_cast<std::size_t>(kind)];
                dropped = slot != nullptr;
                slot = m;
            }
        }
        wake.notify_one();
        return dropped;
    }

    // The next message to send, hello first; empty when closing.
    std::pair<MessageKind, Message> next() {
        std::unique_lock lock(mutex);
        for (;;) {
            if (closing) return {MessageKind::hello, nullptr};
            const auto take = [&](MessageKind k) {
                return std::pair{k, std::exchange(latest[static_cast<std::size_t>(k)], nullptr)};
            };
            if (latest[static_cast<std::size_t>(MessageKind::hello)]) return take(MessageKind::hello);
            if (!replies.empty()) {
                Message m = replies.front();
                replies.pop_front();
                return {MessageKind::rejected, m};
            }
            const auto too_old = std::chrono::steady_clock::now() - kMaxHapticAge;
            while (!haptic.empty() && haptic.front().first < too_old) {
                haptic.pop_front();
                ++stale_haptic;
            }
            if (!haptic.empty()) {
                Message m = haptic.front().second;
                haptic.pop_front();
                return {MessageKind::haptic, m};
            }
            if (latest[static_cast<std::size_t>(MessageKind::frame)] && (!acknowledges || frames_in_flight < kMaxFramesInFlight)) {
                ++frames_in_flight;
                return take(MessageKind::frame);
            }
            for (MessageKind k : {MessageKind::metrics, MessageKind::replay})
                if (latest[static_cast<std::size_t>(k)]) return take(k);
            wake.wait(lock);
        }
    }

    void run() {
        lower_thread_priority();
        for (;;) {
            const auto [kind, m] = next();
            if (!m) return;
            const int sent = mg_websocket_write(connection, MG_WEBSOCKET_OPCODE_BINARY,
                                                reinterpret_cast<const char*>(m->data()), m->size());
            if (sent <= 0) {  // the page went away; its connection thread closes it
                const std::lock_guard lock(mutex);
                closing = true;
                return;
            }
            server->count_sent(kind, m->size());
        }
    }

    void acknowledge() {
        {
            const std::lock_guard lock(mutex);
            acknowledges = true;
            frames_in_flight = std::max(0, frames_in_flight - 1);
        }
        wake.notify_one();
    }

    void close() {
        {
            const std::lock_guard lock(mutex);
            closing = true;
        }
        wake.notify_one();
        if (sender.joinable()) sender.join();
    }
};

ViewerServer::ViewerServer(const ServerOptions& options, TextHandler on_text, ApiHandler on_api)
    : on_text_(std::move(on_text)), on_api_(std::move(on_api)) {
    const auto [address, port] = parse_listen_address(options.listen, options.option_name);
    const fs::path dir = options.assets_dir.empty() ? fs::path(viewer_assets_dir()) : fs::path(options.assets_dir);
    for (const AssetFile& a : kAssets) files_[a.url] = {a.type, read_whole(dir / a.file, options.option_name)};
    if (port != 0)
        if (const std::string problem = listen_problem(address, port); !problem.empty())
            throw Error(options.option_name + " " + options.listen + ": " + problem);

    mg_init_library(0);
    const std::string listening = address + ":" + std::to_string(port);
    // One thread per connection (pages and requests); a websocket stays open without traffic
    // from the page (pings keep it alive); a send that makes no progress for 10 s ends that page.
    const char* config[] = {"listening_ports", listening.c_str(), "num_threads", "16", "request_timeout_ms", "10000",
                            "websocket_timeout_ms", "5000", "enable_websocket_ping_pong", "yes",
                            "enable_keep_alive", "yes", nullptr};
    mg_callbacks callbacks{};
    mg_init_data init{};
    init.callbacks = &callbacks;
    init.user_data = this;
    init.configuration_options = config;
    char error_text[256] = "";
    mg_error_data error{};
    error.text = error_text;
    error.text_buffer_size = sizeof error_text;
    context_ = mg_start2(&init, &error);
    if (!context_) {
        const std::string problem = listen_problem(address, port);
        throw Error(options.option_name + " " + options.listen + ": " + (problem.empty() ? error_text : problem));
    }
    mg_set_request_handler(context_, "/", &ViewerServer::on_request, this);
    mg_set_websocket_handler(context_, "/ws", &ViewerServer::on_ws_connect, &ViewerServer::on_ws_ready,
                             &ViewerServer::on_ws_data, &ViewerServer::on_ws_close, this);
    mg_server_port ports[4];
    const int n = mg_get_server_ports(context_, 4, ports);
    port_ = n > 0 ? ports[0].port : port;
    url_ = "http://" + address + ":" + std::to_string(port_) + "/";
}

ViewerServer::~ViewerServer() {
    if (context_) mg_stop(context_);  // each page's close handler joins its sender
    std::map<const mg_connection*, std::shared_ptr<Client>> left;
    {
        const std::lock_guard lock(mutex_);
        left.swap(clients_);
    }
    for (auto& [connection, client] : left) client->close();
}

int ViewerServer::on_request(mg_connection* conn, void* self_ptr) {
    auto* self = static_cast<ViewerServer*>(self_ptr);
    const mg_request_info* info = mg_get_request_info(conn);
    const std::string path = info->local_uri_raw ? info->local_uri_raw : "";
    const std::string method = info->request_method ? info->request_method : "";
    const auto reply = [&](int status, const char* type, const std::string& body) {
        mg_printf(conn,
                  "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
                  "X-Content-Type-Options: nosniff\r\n\r\n",
                  status, mg_get_response_code_text(conn, status), type, body.size());
        if (method != "HEAD") mg_write(conn, body.data(), body.size());
        return status;
    };
    if (method != "GET" && method != "HEAD") return reply(405, "text/plain", "method not allowed\n");
    if (path.rfind("/api/", 0) == 0) {
        const std::optional<std::string> json = self->on_api_(path, info->query_string ? info->query_string : "");
        return json ? reply(200, "application/json", *json) : reply(404, "application/json", "{\"error\":\"not found\"}\n");
    }
    const auto file = self->files_.find(path);  // exact names only: nothing outside the page's files
    if (file == self->files_.end()) return reply(404, "text/plain", "not found\n");
    return reply(200, file->second.first.c_str(), file->second.second);
}

int ViewerServer::on_ws_connect(const mg_connection*, void*) { return 0; }

void ViewerServer::on_ws_ready(mg_connection* conn, void* self_ptr) {
    auto* self = static_cast<ViewerServer*>(self_ptr);
    auto client = std::make_shared<Client>();
    client->connection = conn;
    client->server = self;
    {
        const std::lock_guard lock(self->mutex_);
        client->id = self->next_client_id_++;
        client->latest = self->newest_;
        self->clients_[conn] = client;
        ServerCounters& c = self->counters_;
        ++c.clients_total;
        c.clients_now = static_cast<std::int64_t>(self->clients_.size());
        c.clients_max = std::max(c.clients_max, c.clients_now);
    }
    client->sender = std::thread([client] { client->run(); });
}

int ViewerServer::on_ws_data(mg_connection* conn, int bits, char* data, std::size_t length, void* self_ptr) {
    auto* self = static_cast<ViewerServer*>(self_ptr);
    const int opcode = bits & 0x0f;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return 1;
    // Binary frames and continuation fragments are not control messages: the handler refuses them.
    const std::string_view text =
        opcode == MG_WEBSOCKET_OPCODE_TEXT ? std::string_view(data, length) : std::string_view("\x01not a text frame");
    const bool ack = opcode == MG_WEBSOCKET_OPCODE_TEXT && text == kAck;  // flow control, not a control message
    std::shared_ptr<Client> client;
    {
        const std::lock_guard lock(self->mutex_);
        const auto it = self->clients_.find(conn);
        if (it != self->clients_.end()) client = it->second;
        if (!ack) ++self->counters_.control_received;
    }
    if (ack) {
        if (client) client->acknowledge();
        return 1;
    }
    self->on_text_(client ? client->id : 0, text);
    return 1;
}

void ViewerServer::on_ws_close(const mg_connection* conn, void* self_ptr) {
    auto* self = static_cast<ViewerServer*>(self_ptr);
    std::shared_ptr<Client> client;
    {
        const std::lock_guard lock(self->mutex_);
        const auto it = self->clients_.find(conn);
        if (it == self->clients_.end()) return;
        client = it->second;
        self->clients_.erase(it);
        self->counters_.clients_now = static_cast<std::int64_t>(self->clients_.size());
    }
    client->close();
}

void ViewerServer::set_hello(Message hello) {
    broadcast(MessageKind::hello, hello);  // pages that came before it get it now
}

void ViewerServer::broadcast(MessageKind kind, const Message& message) {
    std::vector<std::shared_ptr<Client>> targets;
    {
        const std::lock_guard lock(mutex_);
        if (kind != MessageKind::haptic && kind != MessageKind::rejected) newest_[static_cast<std::size_t>(kind)] = message;
        targets.reserve(clients_.size());
        for (const auto& [connection, client] : clients_) targets.push_back(client);
    }
    std::int64_t dropped = 0;
    for (const auto& client : targets) dropped += client->offer(kind, message) ? 1 : 0;
    if (dropped == 0) return;
    const std::lock_guard lock(mutex_);
    counters_.messages_dropped += dropped;
    if (kind == MessageKind::frame) counters_.frames_dropped += dropped;
}

void ViewerServer::send_to(std::uint64_t id, MessageKind kind, const Message& message) {
    std::shared_ptr<Client> target;
    {
        const std::lock_guard lock(mutex_);
        for (const auto& [connection, client] : clients_)
            if (client->id == id) target = client;
    }
    if (target) target->offer(kind, message);
}

void ViewerServer::count_sent(MessageKind kind, std::size_t bytes) {
    const std::lock_guard lock(mutex_);
    ++counters_.messages_sent;
    if (kind == MessageKind::frame) ++counters_.frames_sent;
    counters_.bytes_sent += static_cast<std::int64_t>(bytes);
}

ServerCounters ViewerServer::counters() const {
    const std::lock_guard lock(mutex_);
    return counters_;
}

}  // namespace videt::viewer
