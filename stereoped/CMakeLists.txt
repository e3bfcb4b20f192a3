# The public interface: stereoped::stereoped (stereoped/stereoped.h), what programs embed.
stereoped_add_library(stereoped_api
  SOURCES stereoped.cc
  PUBLIC_DEPS stereoped_pipeline stereoped_io stereoped_calib opencv_core)
add_library(stereoped INTERFACE)
target_link_libraries(stereoped INTERFACE stereoped_api)
add_library(stereoped::stereoped ALIAS stereoped)
install(TARGETS stereoped EXPORT stereopedTargets)
