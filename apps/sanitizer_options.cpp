// Built into the `videt` command under VIDET_SANITIZE only: the sanitizers' defaults for it
// (ASAN_OPTIONS still sets any flag, these included).
//
// intercept_tls_get_addr=0: the command loads the OpenCV adapter with dlopen
// (opencv_adapter.hpp), and OpenCV's libraries then hold thread-local storage that glibc
// allocates on demand. LeakSanitizer's own tracking of that storage crashes at exit with glibc
// 2.36 and clang 14's runtime ("Tracer caught signal 11" after "TLS at ...", google/sanitizers
// issue 1322); without it, those blocks are scanned as the heap blocks they are, and `videt
// calibrate` exits with no leak reported.
extern "C" const char* __asan_default_options() { return "intercept_tls_get_addr=0"; }
