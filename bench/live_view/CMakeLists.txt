# Recording cost per message, and the Foxglove bridge idle and with one client on loopback.
add_executable(bench_live_view bench_live_view.cpp)
target_link_libraries(bench_live_view PRIVATE engrais::recording engrais::foxglove Boost::boost
  Threads::Threads benchmark::benchmark engrais_warnings)
