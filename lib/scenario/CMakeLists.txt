steplab_add_library(NAME scenario ROOT lib
  SOURCES yaml_reader.cc scenario.cc
  DEPS steplab::walk steplab::lip yaml-cpp Eigen3::Eigen)
