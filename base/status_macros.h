#pragma once

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// Early returns on error, for functions that return absl::Status or
// absl::StatusOr<T> (Debian 12's Abseil, 20220623, has no such macros).
//
//   RETURN_IF_ERROR(socket.Connect(address));
//   ASSIGN_OR_RETURN(auto model, LoadModel(path));   // model is the value
//
// RETURN_IF_ERROR evaluates a Status once and returns it when not OK.
// ASSIGN_OR_RETURN evaluates a StatusOr once, returns its status when not
// OK, else moves its value into `lhs` (a declaration or an lvalue; use
// `auto` where a type would hold a comma).

#define RETURN_IF_ERROR(expr)                                                   \
  do {                                                                          \
    if (::absl::Status legd_status_macro_ = (expr); !legd_status_macro_.ok()) { \
      return legd_status_macro_;                                                \
    }                                                                           \
  } while (false)

#define ASSIGN_OR_RETURN(lhs, rexpr) \
  LEGD_ASSIGN_OR_RETURN_IMPL_(LEGD_STATUS_MACRO_CONCAT_(legd_status_or_, __LINE__), lhs, rexpr)

#define LEGD_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, rexpr)  \
  auto statusor = (rexpr);                                 \
  if (!statusor.ok()) return std::move(statusor).status(); \
  lhs = std::move(statusor).value()

#define LEGD_STATUS_MACRO_CONCAT_INNER_(a, b) a##b
#define LEGD_STATUS_MACRO_CONCAT_(a, b) LEGD_STATUS_MACRO_CONCAT_INNER_(a, b)
