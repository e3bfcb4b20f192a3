# The verifier stage library is added by its issue.
