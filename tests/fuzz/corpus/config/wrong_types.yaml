detector:
  min_score: "high"
  nms_iou: [1, 2]
  scales: 3
