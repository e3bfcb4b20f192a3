# What every library shares and nothing else needs: the options-check helper.
stereoped_add_library(stereoped_common
  SOURCES
    options_check.cc)
