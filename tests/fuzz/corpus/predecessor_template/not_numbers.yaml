upper_body_detector:
  x_size: 2
  y_size: 2
  upper_body_template: [1, x, {a: 1}, .nan]
