# Every file format and source: rig files (ETH proto / cam*.cal, KITTI calib.txt, OpenCV YAML),
# stereo sequences, .idl and PASCAL annotations, template banks, KITTI disparity PNGs, run
# records, atomic output files.
stereoped_add_library(stereoped_io
  SOURCES
    number_parsing.cc
    text_proto.cc
    eth_proto_rig.cc
    eth_cal_rig.cc
    opencv_yaml_rig.cc
    kitti_calib_rig.cc
    rig_reader.cc
    sequence.cc
    idl.cc
    pascal_annotation.cc
    annotated_frames.cc
    output_files.cc
    run_folder.cc
    frame_source.cc
    run_records.cc
    template_bank_io.cc
    yaml_text.cc
    kitti_disparity_io.cc
    data_dirs.cc
    jointdeep_weights_io.cc
  PUBLIC_DEPS stereoped_calib stereoped_detector stereoped_verifier opencv_core
  PRIVATE_DEPS opencv_imgcodecs opencv_imgproc opencv_videoio yaml-cpp nlohmann_json::nlohmann_json)
