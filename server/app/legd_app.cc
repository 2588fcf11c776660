#include "server/app/legd_app.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/stubs/common.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/grpcpp.h"
#include "legd/version.h"
#include "drivers/r2000/capture_file.h"
#include "server/app/bag_replay_source.h"
#include "server/app/capture_replay_source.h"
#include "server/app/r2000_source.h"
#include "server/app/sim_source.h"
#include "sim/sim_motors.h"
#include "drivers/roboclaw/roboclaw_motors.h"
#include "absl/strings/match.h"
#include "server/common/logging.h"
#include "base/source_uri.h"
#include "server/rpc/frame_transform.h"
#include "server/rpc/proto_enums.h"
#include "server/web/view_frame.h"
#include "absl/strings/strip.h"

namespace legd {
namespace {

google::protobuf::Timestamp ToProto(absl::Time t) {
  return google::protobuf::util::TimeUtil::NanosecondsToTimestamp(absl::ToUnixNanos(t));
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
      publisher_(config.robot(), config.following().lock(), clock, &metrics_),
      view_frames_(config.robot()) {}

absl::StatusOr<std::unique_ptr<LegdApp>> LegdApp::Start(const v1::DaemonConfig& config,
                                                        const std::string& config_file,
                                                        const Clock* clock) {
  // The token file is checked before anything listens.
  auto auth = rpc::AuthPolicy::FromConfig(config.server());
  if (!auth.ok()) return auth.status();
  std::unique_ptr<LegdApp> app(new LegdApp(config, config_file, clock, std::move(*auth)));
  app->RegisterBuildMetrics();

  app->components_.Set("metrics", v1::COMPONENT_STATE_STARTING);
  auto metrics_http = metrics::MetricsHttpServer::Start(config.server().metrics_address(),
                                                        app->metrics_);
  if (!metrics_http.ok()) {
    app->components_.Set("metrics", v1::COMPONENT_STATE_FAILED,
                         std::string(metrics_http.status().message()));
    return metrics_http.status();
  }
  app->metrics_http_ = std::move(*metrics_http);
  app->metrics_listen_address_ = app->metrics_http_->listen_address();
  app->components_.Set("metrics", v1::COMPONENT_STATE_RUNNING,
                       absl::StrCat("http://", app->metrics_http_->listen_address(), "/metrics"));

  // The live view controls following, so it starts once following has
  // (the source starts it), and before the source delivers the first scan.
  if (auto s = app->StartSource(); !s.ok()) return s;

  app->components_.Set("grpc_server", v1::COMPONENT_STATE_STARTING);
  const rpc::CallEnv env{&app->auth_, &app->limiter_, clock};
  app->daemon_service_ = std::make_unique<DaemonService>(app.get(), env);
  app->perception_service_ = std::make_unique<rpc::PerceptionService>(&app->publisher_, env);
  app->following_service_ =
      std::make_unique<rpc::FollowingService>(&app->publisher_, app->following_.get(), env);
  auto grpc = GrpcServer::Start(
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
  app->components_.Set("grpc_server", v1::COMPONENT_STATE_RUNNING,
                       absl::StrCat(app->grpc_->listen_address(),
                                    config.server().tls_cert_file().empty() ? " (plaintext)"
                                    : config.server().tls_client_ca_file().empty() ? " (TLS)"
                                                                                   : " (mutual TLS)",
                                    app->auth_.has_token() ? ", token auth" : ", control from loopback only"));
  app->grpc_->SetServing(true);
  return app;
}

LegdApp::~LegdApp() { Stop(); }

absl::Status LegdApp::StartSource() {
  const std::string& uri = config_.source().lidar_uri();
  if (uri.empty() || uri == "none") {
    // Without a source the pipeline has nothing to run on; say so rather
    // than pretend.
    components_.Set("source", v1::COMPONENT_STATE_DISABLED, "no scan source configured");
    if (auto s = StartFollowing(nullptr); !s.ok()) return s;
    return StartWeb();
  }
  const auto config_error = [](const absl::Status& s) {
    return absl::Status(s.code() == absl::StatusCode::kNotFound ? s.code()
                                                               : absl::StatusCode::kInvalidArgument,
                        absl::StrCat("source.lidar_uri: ", s.message()));
  };
  auto parsed = ParseSourceUri(uri);
  if (!parsed.ok()) return config_error(parsed.status());
  ScanSourceInterface::FrameCallback on_frame = [this](const ScanFrame& f, size_t k) {
    // A scan is complete by the time it arrives at the latest: a sensor clock
    // mapped a few milliseconds ahead must not make latencies negative.
    const absl::Time arrived = clock_->Now();
    const MonoTime arrival = ArrivalOf(f, clock_->Monotonic());
    const absl::Time completed = std::min(f.completed_time == absl::InfinitePast() ? arrived : f.completed_time, arrived);
    const ScanFrame* frame = &f;
    ScanFrame with_pose;
    if (!f.sensor_pose && following_ != nullptr) {
      // No odometry from the source: the wheels' own, when they have encoders.
      if (auto pose = following_->OdometryPose()) {
        with_pose = f;
        with_pose.sensor_pose = pose;
        frame = &with_pose;
      }
    }
    const PipelineOutput out = processor_->Process(*frame, k);
    const uint64_t scan_sequence = processor_->scans();
    publisher_.OnScan(frame->scan, scan_sequence, frame->scan.sequence, frame->sensor_pose, out, completed);
    if (following_ != nullptr) following_->OnScan(*frame, out, scan_sequence, arrival);
    PublishView(*frame, out, scan_sequence, absl::ToDoubleSeconds(clock_->Now() - completed));
  };
  ScanSourceInterface::StateCallback on_state = [this](v1::ComponentState state,
                                                       const std::string& detail) {
    components_.Set("source", state, detail);
  };
  std::unique_ptr<ScanSourceInterface> source;
  if (parsed->scheme == "bag") {
    auto bag = drivers::ParseBagUri(uri);
    if (!bag.ok()) return config_error(bag.status());
    if (!std::ifstream(bag->path).good()) {
      return config_error(absl::NotFoundError(absl::StrCat("cannot read bag '", bag->path, "'")));
    }
    source = std::make_unique<BagReplaySource>(*bag, on_frame, on_state);
  } else if (parsed->scheme == "capture") {
    if (auto s = CheckUriKeys(*parsed, {"loop", "rate"}); !s.ok()) return config_error(s);
    CaptureReplaySource::Options o;
    o.path = parsed->path;
    auto loop = BoolParam(*parsed, "loop", false);
    if (!loop.ok()) return config_error(loop.status());
    auto rate = PositiveParam(*parsed, "rate", 1.0);
    if (!rate.ok()) return config_error(rate.status());
    o.loop = *loop;
    o.rate = *rate;
    // Small files: read and check them now, so a bad capture stops start-up.
    auto packets = r2000::ReadCaptureFile(o.path);
    if (!packets.ok()) return config_error(packets.status());
    source = std::make_unique<CaptureReplaySource>(o, std::move(*packets), on_frame, on_state);
  } else if (parsed->scheme == "sim") {
    auto sim_uri = sim::LoadSimUri(uri);
    if (!sim_uri.ok()) return config_error(sim_uri.status());
    // The simulated LiDAR sits at the base origin (scenario.proto RobotSpec):
    // a configured mounting pose would misplace everything the robot sees.
    if (const Rigid2 m = rpc::FrameTransform::SensorOnBase(config_.robot()); m.x != 0 || m.y != 0 || m.yaw != 0) {
      return absl::InvalidArgumentError(
          "robot.sensor_x_m, sensor_y_m, sensor_yaw_rad: the simulated LiDAR sits at the base origin; "
          "leave them at 0 with a sim:// lidar");
    }
    auto sim = SimSource::Create(*sim_uri, clock_, &metrics_, on_frame, on_state);
    if (!sim.ok()) return sim.status();
    source = std::move(*sim);
  } else if (parsed->scheme == "r2000") {
    auto options = r2000::R2000OptionsFromUri(*parsed);
    if (!options.ok()) return config_error(options.status());
    // A device that is not there yet is not a start-up error: the source
    // keeps trying (DEGRADED) until it answers.
    source = std::make_unique<R2000Source>(*options, clock_, &metrics_, on_frame, on_state);
  } else {
    return config_error(absl::InvalidArgumentError(absl::StrCat(
        "unsupported scheme '", parsed->scheme, "://' (want sim://, r2000://, bag://, capture:// or none)")));
  }
  auto processor = ScanProcessor::Create(config_, parsed->path, &metrics_);
  if (!processor.ok()) return processor.status();
  processor_ = std::move(*processor);
  // Owned by the app from here, so a failure below stops following before
  // the source goes (the motor loop is already running).
  source_ = std::move(source);
  if (auto s = StartFollowing(source_.get()); !s.ok()) return s;
  if (auto s = StartWeb(); !s.ok()) return s;
  components_.Set("source", v1::COMPONENT_STATE_STARTING, absl::StrCat("opening ", uri));
  source_->Start();
  return absl::OkStatus();
}

absl::Status LegdApp::StartFollowing(ScanSourceInterface* source) {
  const std::string& uri = config_.motors().uri();
  auto* sim = dynamic_cast<SimSource*>(source);
  std::unique_ptr<motors::MotorInterface> m;
  if (uri == "sim" || (uri == "auto" && sim != nullptr)) {
    if (sim == nullptr) {
      return absl::InvalidArgumentError("motors.uri: sim moves the simulated robot and needs a sim:// lidar");
    }
    m = std::make_unique<sim::SimMotors>(sim->scene());
  } else if (uri == "none" || uri == "auto") {
    m = std::make_unique<motors::NoMotors>();
  } else if (absl::StartsWith(uri, "roboclaw://")) {
    auto parsed = ParseSourceUri(uri);
    if (!parsed.ok()) return absl::InvalidArgumentError(absl::StrCat("motors.uri: ", parsed.status().message()));
    auto options = roboclaw::RoboClawOptionsFromUri(*parsed);
    if (!options.ok()) return absl::InvalidArgumentError(absl::StrCat("motors.uri: ", options.status().message()));
    auto rc = roboclaw::RoboClawMotors::Open(*options);
    if (!rc.ok()) return absl::Status(rc.status().code(), absl::StrCat("motors.uri: ", rc.status().message()));
    m = std::move(*rc);
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "motors.uri: '", uri, "' is not supported (want auto, sim, none or roboclaw://DEVICE?...)"));
  }
  following_ = std::make_unique<FollowingRunner>(config_.following(), config_.robot(), std::move(m), clock_, &metrics_,
                                                 &components_, &publisher_);
  following_->Start();
  return absl::OkStatus();
}

absl::Status LegdApp::StartWeb() {
  const std::string& address = config_.server().web_address();
  if (address.empty() || address == "none") {
    components_.Set("web", v1::COMPONENT_STATE_DISABLED, "live view off (server.web_address)");
    return absl::OkStatus();
  }
  web::WebServer::Options o;
  o.address = address;
  o.allowed_hosts.assign(config_.server().web_allowed_hosts().begin(), config_.server().web_allowed_hosts().end());
  o.tls_configured = !config_.server().tls_cert_file().empty();
  auto w = web::WebServer::Start(o, &auth_, following_.get(), clock_, &metrics_);
  if (!w.ok()) {
    components_.Set("web", v1::COMPONENT_STATE_FAILED, std::string(w.status().message()));
    return w.status();
  }
  web_ = std::move(*w);
  web_listen_address_ = web_->listen_address();
  components_.Set("web", v1::COMPONENT_STATE_RUNNING, absl::StrCat("http://", web_listen_address_, "/"));
  return absl::OkStatus();
}

void LegdApp::PublishView(const ScanFrame& frame, const PipelineOutput& out, uint64_t scan_sequence,
                          double latency_s) {
  view_latency_.Add(latency_s);
  if (web_ == nullptr || following_ == nullptr || !web_->WantsFrame()) return;
  web::ViewInputs in;
  in.scan = &frame.scan;
  in.scan_sequence = scan_sequence;
  in.sensor_pose = frame.sensor_pose;
  in.out = &out;
  in.lock = following_->Snapshot();
  in.setpoint = following_->LastSent();
  in.scan_rate_hz = processor_->scan_rate_hz();
  in.latency_p50_ms = 1000 * view_latency_.Quantile(0.5);
  in.latency_p99_ms = 1000 * view_latency_.Quantile(0.99);
  for (const auto& t : publisher_.Stats()) in.dropped_frames += t.dropped;
  for (const auto& c : components_.Snapshot()) {
    in.components.push_back({c.name, std::string(absl::StripPrefix(v1::ComponentState_Name(c.state), "COMPONENT_STATE_")),
                             c.detail});
  }
  if (processor_->mot_running().ground_truth > 0) in.mot = processor_->mot_running();
  in.token_required = auth_.has_token();
  web_->Publish(web::BuildViewFrame(in, view_frames_, config_.following()).dump());
}

void LegdApp::RegisterBuildMetrics() {
  metrics_
      .NewGaugeFamily("legd_build_info", "Always 1; the labels say which legd build is running")
      ->Add({{"version", kVersion},
             {"git_commit", kGitCommit},
             {"grpc_version", grpc::Version()}})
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
  auto log = GetLogger("daemon");
  log->info("stopping");
  // Health first, so load balancers and `legctl health` see NOT_SERVING while
  // the rest winds down.
  if (grpc_ != nullptr) grpc_->SetServing(false);
  // The wheels get their zero first.
  if (following_ != nullptr) following_->Stop();
  // Sources stop before the servers, so no scan is processed half-way
  // through the shutdown.
  if (source_ != nullptr) source_->Stop();
  // Streams end with a clear status rather than a cancellation.
  publisher_.CloseAll(absl::UnavailableError("legd is shutting down"));
  // The metrics server stops beside the gRPC shutdown (its civetweb stop is
  // woken by a connection, so it takes milliseconds, but it need not wait).
  // The live view too: a browser that stopped reading can hold its sender
  // for the 2 s write timeout.
  std::thread metrics_stop([this] {
    metrics_http_.reset();
    web_.reset();
  });
  if (grpc_ != nullptr) {
    components_.Set("grpc_server", v1::COMPONENT_STATE_STOPPED, "shutting down");
    grpc_->Shutdown(absl::Seconds(config_.server().shutdown_deadline_seconds()));
  }
  metrics_stop.join();
  components_.Set("metrics", v1::COMPONENT_STATE_STOPPED);
  if (!web_listen_address_.empty()) components_.Set("web", v1::COMPONENT_STATE_STOPPED);
  log->info("stopped");
}

v1::GetStatusResponse LegdApp::GetStatus() const {
  v1::GetStatusResponse r;
  r.set_version(kVersion);
  r.set_git_commit(kGitCommit);
  r.set_grpc_version(grpc::Version());
  r.set_protobuf_version(google::protobuf::internal::VersionString(GOOGLE_PROTOBUF_VERSION));
  *r.mutable_start_time() = ToProto(start_time_);
  r.set_uptime_seconds(absl::ToDoubleSeconds(clock_->Monotonic() - start_mono_));
  auto* c = r.mutable_config();
  c->set_config_file(config_file_);
  *c->mutable_effective() = config_;
  c->set_grpc_listen_address(grpc_listen_address_);
  c->set_metrics_listen_address(metrics_listen_address_);
  for (const auto& e : components_.Snapshot()) {
    auto* s = r.add_components();
    s->set_name(e.name);
    s->set_state(e.state);
    s->set_detail(e.detail);
    *s->mutable_since() = ToProto(e.since);
  }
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
    f->set_lock_state(rpc::ShortName(lock.lock.state));
    f->set_track_id(lock.lock.track_id);
    f->set_following_enabled(lock.following_enabled);
    f->set_emergency_stop(lock.emergency_stop);
    f->set_linear_mps(sent.linear_mps);
    f->set_angular_radps(sent.angular_radps);
    f->set_limit_reason(rpc::ShortName(sent.limit_reason));
  }
  return r;
}

std::string LegdApp::HeartbeatLine() const {
  const int64_t up = absl::ToInt64Seconds(clock_->Monotonic() - start_mono_);
  std::string line = absl::StrCat("legd up ", up, "s | grpc ", grpc_listen_address_, " | metrics ",
                                  metrics_listen_address_);
  if (!web_listen_address_.empty()) absl::StrAppend(&line, " | view http://", web_listen_address_, "/");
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

}  // namespace legd
