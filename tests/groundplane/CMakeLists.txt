# Tests of the groundplane stage.
