# The detector stage library is added by its issue.
