#include "server/app/legd_app.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/source_uri.h"
#include "base/status_macros.h"
#include "drivers/builtin/builtin_drivers.h"
#include "google/protobuf/stubs/common.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/grpcpp.h"
#include "legd/version.h"
#include "proto/oneof_copy.h"
#include "server/common/logging.h"
#include "server/config/config_update.h"
#include "server/config/sensor_config.h"
#include "server/rpc/frame_transform.h"
#include "server/rpc/proto_enums.h"

namespace legd::app {
namespace {

google::protobuf::Timestamp ToProto(absl::Time t) {
  return google::protobuf::util::TimeUtil::NanosecondsToTimestamp(absl::ToUnixNanos(t));
}

// The robot as the parts downstream of the pipeline see it: the frame
// people come in (the rig's reference) as its sensor.
v1::RobotConfig ReferenceRobot(const v1::DaemonConfig& config) {
  v1::RobotConfig robot = config.robot();
  const std::vector<v1::SensorConfig> sensors = config::SensorsOf(config);
  if (config.source().sensors_size() == 0 || sensors.empty()) return robot;
  if (sensors.size() == 1) {
    robot.set_sensor_x_m(sensors[0].x_m());
    robot.set_sensor_y_m(sensors[0].y_m());
    robot.set_sensor_yaw_rad(sensors[0].yaw_rad());
    robot.set_sensor_frame_id(sensors[0].frame_id());
  } else {
    robot.set_sensor_x_m(0);
    robot.set_sensor_y_m(0);
    robot.set_sensor_yaw_rad(0);
    robot.set_sensor_frame_id(robot.base_frame_id());
  }
  return robot;
}

// The "source" component with one LiDAR, "source.NAME" for each of several.
std::string SourceComponent(const v1::SensorConfig& sensor) {
  return sensor.name().empty() ? "source" : absl::StrCat("source.", sensor.name());
}

}  // namespace

LegdApp::LegdApp(const v1::DaemonConfig& config, std::string config_file, const Clock* clock,
                 rpc::AuthPolicy auth)
    : config_(config),
      config_file_(std::move(config_file)),
      clock_(clock),
      start_time_(clock->Now()),
      start_mono_(clock->Monotonic()),
      components_(clock, &metrics_),
      auth_(std::move(auth)),
      limiter_(config.server().max_streams_per_connection()),
      publisher_(ReferenceRobot(config), config.following().lock(), clock, &metrics_),
      view_frames_(ReferenceRobot(config)),
      recorder_(clock, &metrics_),
      frame_recorder_(config, clock, &publisher_, &components_, &recorder_),
      foxglove_feeds_(config, clock, &publisher_, &components_),
      effective_(config) {}

absl::StatusOr<std::unique_ptr<LegdApp>> LegdApp::Start(
    const v1::DaemonConfig& config, const std::string& config_file, const Clock* clock,
    std::function<void(MonoTime)> motion_alive) {
  // The token file is checked before anything listens.
  ASSIGN_OR_RETURN(auto auth, rpc::AuthPolicy::FromConfig(config.server()));
  std::unique_ptr<LegdApp> app(new LegdApp(config, config_file, clock, std::move(auth)));
  app->RegisterBuildMetrics();
  app->motion_alive_ = std::move(motion_alive);

  app->components_.Set("metrics", v1::COMPONENT_STATE_STARTING);
  auto metrics_http =
      metrics::MetricsHttpServer::Start(config.server().metrics_address(), app->metrics_);
  if (!metrics_http.ok()) {
    app->components_.Set("metrics", v1::COMPONENT_STATE_FAILED,
                         std::string(metrics_http.status().message()));
    return metrics_http.status();
  }
  app->metrics_http_ = std::move(*metrics_http);
  app->metrics_listen_address_ = app->metrics_http_->listen_address();
  app->components_.Set("metrics", v1::COMPONENT_STATE_RUNNING,
                       absl::StrCat("http://", app->metrics_http_->listen_address(), "/metrics"));

  // Recording starts before the first scan, so it holds them all.
  if (!config.recording().path().empty()) {
    RETURN_IF_ERROR(app->frame_recorder_.Start(config.recording()));
  }
  // The live view controls following, so it starts once following has
  // (the source starts it), and before the source delivers the first scan.
  RETURN_IF_ERROR(app->StartSource());

  app->components_.Set("grpc_server", v1::COMPONENT_STATE_STARTING);
  const rpc::CallEnv env{&app->auth_, &app->limiter_, clock};
  app->daemon_service_ =
      std::make_unique<rpc::DaemonService>(app.get(), app.get(), env, app.get(), app.get());
  app->perception_service_ = std::make_unique<rpc::PerceptionService>(
      &app->publisher_, env, app->IngestDoor(), app->IngestFrameId());
  app->following_service_ =
      std::make_unique<rpc::FollowingService>(&app->publisher_, app->following_.get(), env);
  auto grpc = rpc::GrpcServer::Start(
      config.server(), {{v1::Daemon::service_full_name(), app->daemon_service_.get()},
                        {v1::Perception::service_full_name(), app->perception_service_.get()},
                        {v1::Following::service_full_name(), app->following_service_.get()}});
  if (!grpc.ok()) {
    app->components_.Set("grpc_server", v1::COMPONENT_STATE_FAILED,
                         std::string(grpc.status().message()));
    return grpc.status();
  }
  app->grpc_ = std::move(*grpc);
  app->grpc_listen_address_ = app->grpc_->listen_address();
  app->components_.Set(
      "grpc_server", v1::COMPONENT_STATE_RUNNING,
      absl::StrCat(app->grpc_->listen_address(),
                   config.server().tls_cert_file().empty()        ? " (plaintext)"
                   : config.server().tls_client_ca_file().empty() ? " (TLS)"
                                                                  : " (mutual TLS)",
                   app->auth_.has_token() ? ", token auth" : ", control from loopback only"));
  {
    legd::MutexLock l(&app->health_mu_);
    app->health_ = app->grpc_.get();
    app->perception_up_ = app->PerceptionUpLocked();
    app->grpc_->SetServiceUp(v1::Perception::service_full_name(), app->perception_up_);
  }
  app->grpc_->SetServing(true);
  return app;
}

bool LegdApp::PerceptionUpLocked() const {
  if (source_states_.empty()) return false;  // no LiDAR: no data will come
  for (const auto& [name, state] : source_states_) {
    if (state != v1::COMPONENT_STATE_RUNNING) return false;
  }
  return true;
}

void LegdApp::NoteSourceState(const std::string& component, v1::ComponentState state) {
  legd::MutexLock l(&health_mu_);
  source_states_[component] = state;
  // Only on a change: drivers repeat RUNNING every second, and each set
  // goes to every health watcher.
  const bool up = PerceptionUpLocked();
  if (health_ == nullptr || up == perception_up_) return;
  perception_up_ = up;
  health_->SetServiceUp(v1::Perception::service_full_name(), up);
}

LegdApp::~LegdApp() { Stop(); }

absl::Status LegdApp::StartSource() {
  const std::vector<v1::SensorConfig> sensors = config::SensorsOf(config_);
  if (sensors.empty()) {
    // Without a source the pipeline has nothing to run on; say so rather
    // than pretend.
    components_.Set("source", v1::COMPONENT_STATE_DISABLED, "no scan source configured");
    RETURN_IF_ERROR(StartFollowing());
    return StartWeb();
  }
  std::vector<pipeline::RigSensor> rig;
  for (const auto& s : sensors) {
    rig.push_back(
        {s.name(), s.frame_id(), Rigid2{s.x_m(), s.y_m(), s.yaw_rad()}, s.covers_stop_zone()});
  }
  // Simulated LiDARs' poses are one world's; other sources' are their own.
  const bool simulated = std::all_of(sensors.begin(), sensors.end(),
                                     [](const v1::SensorConfig& s) { return s.has_sim(); });
  rig_ = std::make_unique<pipeline::SensorRig>(std::move(rig), config_.robot().base_frame_id(),
                                               simulated);
  source::SourceRegistry kinds;
  RETURN_IF_ERROR(builtin::RegisterBuiltinSources(&kinds));
  source::SourceSharing sharing;
  for (size_t k = 0; k < sensors.size(); ++k) {
    ASSIGN_OR_RETURN(auto source, CreateSource(kinds, sensors[k], k, &sharing));
    // Owned by the app from here, so a failure below stops following before
    // the sources go (the motor loop is already running).
    sources_.push_back(std::move(source));
  }
  // The MOT protocol's per-bag conventions go by the bag's name.
  const std::string dataset = sensors[0].has_bag() ? sensors[0].bag().path() : "";
  ASSIGN_OR_RETURN(auto processor, ScanProcessor::Create(config_, dataset, &metrics_));
  processor_ = std::move(processor);
  RETURN_IF_ERROR(StartFollowing());
  RETURN_IF_ERROR(StartWeb());
  ScanLoop::Parts parts;
  parts.clock = clock_;
  parts.processor = processor_.get();
  parts.publisher = &publisher_;
  parts.following = following_.get();
  parts.web = web_.get();
  parts.components = &components_;
  parts.rig = rig_.get();
  parts.view_frames = &view_frames_;
  parts.following_config = config_.following();
  parts.token_required = auth_.has_token();
  scan_loop_ = std::make_unique<ScanLoop>(parts);
  for (size_t k = 0; k < sources_.size(); ++k) {
    components_.Set(SourceComponent(sensors[k]), v1::COMPONENT_STATE_STARTING, "opening");
    NoteSourceState(SourceComponent(sensors[k]), v1::COMPONENT_STATE_STARTING);
    sources_[k]->Start();
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> LegdApp::CreateSource(
    const source::SourceRegistry& kinds, const v1::SensorConfig& sensor, size_t k,
    source::SourceSharing* sharing) {
  v1::SourceConfig one;
  RETURN_IF_ERROR(CopyOneof(sensor, "lidar", &one));
  // What a source kind refuses is a config error (a capture that does not
  // parse, say), except a missing file and a socket that cannot be bound.
  const std::string where = config_.source().sensors_size() > 0
                                ? absl::StrCat("source.sensors[", k, "] (", sensor.name(), ").")
                                : std::string("source.");
  const std::string kind =
      one.GetDescriptor()->FindFieldByNumber(static_cast<int>(one.lidar_case()))->name();
  source::SourceContext context;
  context.clock = clock_;
  context.metrics = &metrics_;
  context.sensor_on_base = Rigid2{sensor.x_m(), sensor.y_m(), sensor.yaw_rad()};
  context.sensor = sensor.name();
  context.sharing = sharing;
  // The loop is built once following and the live view have started, before
  // a source delivers its first frame.
  context.on_frame = [this, k](const ScanFrame& f, size_t index) {
    scan_loop_->OnFrame(f, index, k);
  };
  context.on_state = [this, name = SourceComponent(sensor)](v1::ComponentState state,
                                                            const std::string& detail) {
    components_.Set(name, state, detail);
    NoteSourceState(name, state);
  };
  auto source = kinds.Create(one, std::move(context));
  if (!source.ok()) {
    const absl::Status& s = source.status();
    const bool keep =
        s.code() == absl::StatusCode::kNotFound || s.code() == absl::StatusCode::kUnavailable;
    return absl::Status(keep ? s.code() : absl::StatusCode::kInvalidArgument,
                        absl::StrCat(where, kind, ": ", s.message()));
  }
  return source;
}

source::ScanIngestInterface* LegdApp::IngestDoor() const {
  for (const auto& s : sources_) {
    if (source::ScanIngestInterface* door = s->Ingest()) return door;
  }
  return nullptr;
}

std::string LegdApp::IngestFrameId() const {
  for (size_t k = 0; k < sources_.size(); ++k) {
    if (sources_[k]->Ingest() != nullptr) return rig_->sensor(k).frame_id;
  }
  return config_.robot().sensor_frame_id();
}

absl::Status LegdApp::StartFollowing() {
  motors::MotorRegistry kinds;
  RETURN_IF_ERROR(builtin::RegisterBuiltinMotors(&kinds));
  motors::MotorContext context;
  // The simulated robot's wheels, from the simulated LiDAR(s) that see its world.
  for (const auto& source : sources_) {
    if (!context.simulated) context.simulated = source->SimulatedMotors();
  }
  auto m = kinds.Create(config_.motors(), std::move(context));
  if (!m.ok())
    return absl::Status(m.status().code(), absl::StrCat("motors: ", m.status().message()));
  std::vector<FollowingRunner::Lidar> lidars;
  for (size_t k = 0; rig_ != nullptr && k < rig_->size(); ++k) {
    lidars.push_back({rig_->sensor(k).on_base, rig_->sensor(k).watches_stop_zone});
  }
  following_ = std::make_unique<FollowingRunner>(config_.following(), ReferenceRobot(config_),
                                                 *std::move(m), clock_, &metrics_, &components_,
                                                 &publisher_, std::move(lidars));
  following_->Start(motion_alive_);
  return absl::OkStatus();
}

absl::Status LegdApp::StartWeb() {
  const std::string& address = config_.server().web_address();
  if (address.empty() || address == "none") {
    components_.Set("web", v1::COMPONENT_STATE_DISABLED, "live view off (server.web_address)");
    return StartFoxglove();
  }
  web::WebServer::Options o;
  o.address = address;
  o.allowed_hosts.assign(config_.server().web_allowed_hosts().begin(),
                         config_.server().web_allowed_hosts().end());
  o.tls_configured = !config_.server().tls_cert_file().empty();
  auto w = web::WebServer::Start(o, &auth_, following_.get(), clock_, &metrics_);
  if (!w.ok()) {
    components_.Set("web", v1::COMPONENT_STATE_FAILED, std::string(w.status().message()));
    return w.status();
  }
  web_ = std::move(*w);
  web_listen_address_ = web_->listen_address();
  components_.Set("web", v1::COMPONENT_STATE_RUNNING,
                  absl::StrCat("http://", web_listen_address_, "/"));
  return StartFoxglove();
}

absl::Status LegdApp::StartFoxglove() {
  const v1::ServerConfig& server = config_.server();
  if (server.foxglove_address().empty() || server.foxglove_address() == "none") {
    components_.Set("foxglove", v1::COMPONENT_STATE_DISABLED,
                    "Foxglove connection off (server.foxglove_address)");
    return absl::OkStatus();
  }
  foxglove_ws::FoxgloveServer::Options o;
  o.address = server.foxglove_address();
  o.allowed_hosts.assign(server.web_allowed_hosts().begin(), server.web_allowed_hosts().end());
  o.allowed_origins.assign(server.foxglove_allowed_origins().begin(),
                           server.foxglove_allowed_origins().end());
  o.max_clients = server.foxglove_max_clients();
  o.lidars = std::max<size_t>(1, config::SensorsOf(config_).size());
  o.tls_configured = !server.tls_cert_file().empty();
  o.name = absl::StrCat("legd ", kVersion);
  auto f = foxglove_ws::FoxgloveServer::Start(o, &foxglove_feeds_, &auth_, clock_, &metrics_);
  if (!f.ok()) {
    // A viewer's port, and foxglove_bridge's default too: taken, it must not
    // keep the robot from starting. The component says why.
    components_.Set("foxglove", v1::COMPONENT_STATE_FAILED, std::string(f.status().message()));
    return f.status().code() == absl::StatusCode::kUnavailable ? absl::OkStatus() : f.status();
  }
  foxglove_ = std::move(*f);
  foxglove_listen_address_ = foxglove_->listen_address();
  components_.Set("foxglove", v1::COMPONENT_STATE_RUNNING,
                  absl::StrCat("ws://", foxglove_listen_address_, " (foxglove.websocket.v1)"));
  return absl::OkStatus();
}

void LegdApp::RegisterBuildMetrics() {
  metrics_
      .NewGaugeFamily("legd_build_info", "Always 1; the labels say which legd build is running")
      ->Add({{"version", kVersion}, {"git_commit", kGitCommit}, {"grpc_version", grpc::Version()}})
      ->Set(1);
  // The standard process metric, so dashboards compute uptime and spot restarts.
  metrics_
      .NewGaugeFamily("process_start_time_seconds",
                      "Start time of the process since the Unix epoch, in seconds")
      ->Add({})
      ->Set(absl::ToDoubleSeconds(start_time_ - absl::UnixEpoch()));
}

void LegdApp::Stop() {
  if (stopped_) return;
  stopped_ = true;
  auto log = common::GetLogger("daemon");
  log->info("stopping");
  // Health first, so load balancers and `legctl health` see NOT_SERVING while
  // the rest winds down.
  if (grpc_ != nullptr) grpc_->SetServing(false);
  {
    legd::MutexLock l(&health_mu_);
    health_ = nullptr;
  }
  // The wheels get their zero first.
  if (following_ != nullptr) following_->Stop();
  // Sources stop before the servers, so no scan is processed half-way
  // through the shutdown.
  for (auto& source : sources_) source->Stop();
  // The recording holds everything up to here (the last zero setpoint
  // included) and ends with a complete file.
  StopRecording();
  // Streams end with a clear status rather than a cancellation.
  publisher_.CloseAll(absl::UnavailableError("legd is shutting down"));
  // The metrics server stops beside the gRPC shutdown (its civetweb stop is
  // woken by a connection, so it takes milliseconds, but it need not wait).
  // The live view too: a browser that stopped reading can hold its sender
  // for the 2 s write timeout.
  std::thread metrics_stop([this] {
    metrics_http_.reset();
    web_.reset();
    foxglove_.reset();
  });
  if (grpc_ != nullptr) {
    components_.Set("grpc_server", v1::COMPONENT_STATE_STOPPED, "shutting down");
    grpc_->Shutdown(absl::Seconds(config_.server().shutdown_deadline_s()));
  }
  metrics_stop.join();
  components_.Set("metrics", v1::COMPONENT_STATE_STOPPED);
  if (!web_listen_address_.empty()) components_.Set("web", v1::COMPONENT_STATE_STOPPED);
  if (!foxglove_listen_address_.empty()) components_.Set("foxglove", v1::COMPONENT_STATE_STOPPED);
  log->info("stopped");
}

absl::StatusOr<v1::ReloadModelResponse> LegdApp::ReloadModel(const std::string& path) {
  auto log = common::GetLogger("daemon");
  if (processor_ == nullptr) {
    return absl::FailedPreconditionError("no scan source is configured: no classifier runs");
  }
  std::string before;
  if (absl::Status s = processor_->ReloadModel(path, &before); !s.ok()) {
    log->warn("model reload refused, {} keeps running: {}", processor_->model(),
              std::string(s.message()));
    return s;
  }
  v1::ReloadModelResponse r;
  r.set_classifier(processor_->classifier());
  r.set_model(processor_->model());
  log->info("classifier {} model reloaded: {} (was {})", r.classifier(), r.model(), before);
  return r;
}

absl::StatusOr<v1::UpdateConfigResponse> LegdApp::UpdateConfig(
    const v1::UpdateConfigRequest& request) {
  legd::MutexLock l(&config_mu_);  // one update at a time, each on the one before
  auto update = config::MergeConfigUpdate(effective_, request.config(), request.update_mask());
  if (!update.ok()) {
    common::GetLogger("daemon")->warn("config update refused: {}",
                                      std::string(update.status().message()));
    return update.status();
  }
  v1::UpdateConfigResponse response;
  *response.mutable_effective() = update->config;
  if (request.validate_only()) {
    response.set_updates_total(config_updates_);
    return response;
  }
  if (scan_loop_ != nullptr) {
    scan_loop_->Reconfigure(update->config);
  } else if (following_ != nullptr) {
    following_->UpdateConfig(update->config.following());
  }
  // What the streams, the recording and Foxglove show of following.
  publisher_.SetLockGates(update->config.following().lock());
  frame_recorder_.SetFollowing(update->config.following());
  foxglove_feeds_.SetFollowing(update->config.following());
  effective_ = update->config;
  ++config_updates_;
  last_update_time_ = clock_->Now();
  last_update_paths_ = update->paths;
  response.set_updates_total(config_updates_);
  // Each changed path with its new value, so the log says what runs now.
  std::vector<std::string> shown;
  for (const std::string& path : update->paths)
    shown.push_back(absl::StrCat(path, " = ", config::ValueText(effective_, path)));
  common::GetLogger("daemon")->info("config updated ({}): {}", config_updates_,
                                    absl::StrJoin(shown, "; "));
  return response;
}

absl::StatusOr<v1::RecordingStatus> LegdApp::StartRecording(const std::string& path) {
  v1::RecordingConfig config = config_.recording();
  config.set_path(path);
  RETURN_IF_ERROR(frame_recorder_.Start(config));
  common::GetLogger("daemon")->info("recording to {} (Daemon.StartRecording)", path);
  return recording::StatusProto(frame_recorder_.status());
}

v1::RecordingStatus LegdApp::StopRecording() {
  if (absl::Status s = frame_recorder_.Stop(); !s.ok()) {
    common::GetLogger("daemon")->error("recording ended with an error: {}",
                                       std::string(s.message()));
  }
  return recording::StatusProto(frame_recorder_.status());
}

v1::GetStatusResponse LegdApp::GetStatus() const {
  v1::GetStatusResponse r;
  r.set_version(kVersion);
  r.set_git_commit(kGitCommit);
  r.set_grpc_version(grpc::Version());
  r.set_protobuf_version(google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION));
  *r.mutable_start_time() = ToProto(start_time_);
  r.set_uptime_s(absl::ToDoubleSeconds(clock_->Monotonic() - start_mono_));
  *r.mutable_recording() = recording::StatusProto(frame_recorder_.status());
  auto* c = r.mutable_config();
  c->set_config_file(config_file_);
  {
    legd::MutexLock l(&config_mu_);
    *c->mutable_effective() = effective_;
    c->set_updates_total(config_updates_);
    if (config_updates_ > 0) *c->mutable_last_update_time() = ToProto(last_update_time_);
    for (const std::string& p : last_update_paths_) c->add_last_update_paths(p);
  }
  c->set_grpc_listen_address(grpc_listen_address_);
  c->set_metrics_listen_address(metrics_listen_address_);
  for (const auto& e : components_.Snapshot()) *r.add_components() = e.ToProto();
  auto* pipeline = r.mutable_pipeline();
  pipeline->set_mota(std::numeric_limits<double>::quiet_NaN());
  if (processor_ != nullptr) {
    pipeline->set_scans_total(processor_->scans());
    pipeline->set_scan_rate_hz(processor_->scan_rate_hz());
    pipeline->set_people(static_cast<uint32_t>(processor_->people()));
    pipeline->set_classifier(processor_->classifier());
    pipeline->set_model(processor_->model());
    pipeline->set_mota(processor_->mota());
  }
  for (const auto& t : publisher_.Stats()) {
    auto* s = r.add_streams();
    s->set_rpc(t.rpc);
    s->set_subscribers(static_cast<uint32_t>(t.subscribers));
    s->set_frames_published_total(t.published);
    s->set_frames_sent_total(t.sent);
    s->set_frames_dropped_total(t.dropped);
  }
  if (following_ != nullptr) {
    const following::LockSnapshot lock = following_->Snapshot();
    const following::VelocitySetpoint sent = following_->LastSent();
    auto* f = r.mutable_following();
    f->set_lock_state(rpc::ToProto(lock.lock.state));
    f->set_track_id(lock.lock.track_id);
    f->set_following_enabled(lock.following_enabled);
    f->set_emergency_stop(lock.emergency_stop);
    f->set_linear_mps(sent.linear_mps);
    f->set_angular_radps(sent.angular_radps);
    f->set_limit_reason(rpc::ToProto(sent.limit_reason));
  }
  return r;
}

std::string LegdApp::HeartbeatLine() const {
  const int64_t up = absl::ToInt64Seconds(clock_->Monotonic() - start_mono_);
  std::string line = absl::StrCat("legd up ", up, "s | grpc ", grpc_listen_address_, " | metrics ",
                                  metrics_listen_address_);
  if (!web_listen_address_.empty())
    absl::StrAppend(&line, " | view http://", web_listen_address_, "/");
  if (!foxglove_listen_address_.empty())
    absl::StrAppend(&line, " | foxglove ws://", foxglove_listen_address_);
  absl::StrAppend(&line, " | ", components_.Summary());
  if (processor_ != nullptr) {
    absl::StrAppend(&line, " | scans ", processor_->scans(), " people ", processor_->people());
    if (const double mota = processor_->mota(); !std::isnan(mota)) {
      absl::StrAppend(&line, absl::StrFormat(" MOTA %.1f%%", 100 * mota));
    }
  }
  if (following_ != nullptr) {
    absl::StrAppend(&line, " | ", following_->Summary());
  }
  return line;
}

}  // namespace legd::app
