detector: {min_score: .nan}
