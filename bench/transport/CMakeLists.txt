# Transport latency: in-process bus and two processes over Fast DDS (Engrais path and raw Fast DDS
# side by side). The binary re-runs itself as the pong process (--pong-engrais, --pong-raw).
add_executable(bench_transport bench_transport.cpp)
target_link_libraries(bench_transport PRIVATE engrais::composition engrais::statistics engrais_warnings
  benchmark::benchmark)
# The TU replaces operator new/delete with malloc/free to count allocations; once GCC inlines the
# replaced delete it reports free() on a new'ed pointer, which is exactly the intended pairing.
target_compile_options(bench_transport PRIVATE -Wno-mismatched-new-delete)
