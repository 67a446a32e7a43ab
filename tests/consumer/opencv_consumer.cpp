// Links the installed OpenCV adapter (videt::opencv, component opencv): registers its sources.
#include <videt/opencv/video_sources.hpp>

#include <cstdio>

int main() {
    videt::opencv::register_opencv_sources();
    std::puts("opencv_consumer: the OpenCV sources are registered");
    return 0;
}
