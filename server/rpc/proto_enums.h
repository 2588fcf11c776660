#pragma once

#include "legd/v1/following_service.pb.h"
#include "server/following/following_controller.h"
#include "server/following/target_lock.h"

namespace legd::rpc {

// Following's enums as the API's.
v1::LockState ToProto(following::LockState s);
v1::LockEventKind ToProto(following::LockEvent::Kind k);
v1::LimitReason ToProto(following::LimitReason r);

// The API name without its prefix: "LOCKED", "EMERGENCY_STOP".
std::string ShortName(following::LockState s);
std::string ShortName(following::LimitReason r);

}  // namespace legd::rpc
