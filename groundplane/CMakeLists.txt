# The groundplane stage library is added by its issue.
