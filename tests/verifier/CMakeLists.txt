# Tests of the verifier stage.
