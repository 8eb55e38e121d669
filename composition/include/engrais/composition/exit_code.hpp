// The programs' exit codes, in one place: 2 for bad input (a malformed graph, recording or field,
// a value out of range: std::logic_error and the input error types a program names), 1 for any
// other failure, each with one line on standard error naming the program.
#pragma once

#include <exception>
#include <iostream>
#include <stdexcept>

namespace engrais::composition {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailure = 1;

namespace detail {

template <class First, class... Rest, class Body>
int catching_first(const char* program, Body& body);

template <class... InputErrors, class Body>
int catching_input_errors(const char* program, Body& body) {
  if constexpr (sizeof...(InputErrors) == 0) {
    return body();
  } else {
    return catching_first<InputErrors...>(program, body);
  }
}

template <class First, class... Rest, class Body>
int catching_first(const char* program, Body& body) {
  try {
    return catching_input_errors<Rest...>(program, body);
  } catch (const First& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace detail

// Runs `body` (returning the program's exit code) and maps what it throws to an exit code:
// InputErrors... and std::logic_error (std::invalid_argument, std::out_of_range) are bad input.
template <class... InputErrors, class Body>
int exit_code_of(const char* program, Body&& body) {
  try {
    return detail::catching_input_errors<InputErrors...>(program, body);
  } catch (const std::logic_error& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace engrais::composition
