%YAML:1.0
---
# s%YAML:1.0
---
# stetereoped stereo reoped stereo