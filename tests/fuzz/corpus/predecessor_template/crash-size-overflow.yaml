upper_body_detector:
  x_size: 65536
  y_size: 65536
  upper_body_template: [1]
