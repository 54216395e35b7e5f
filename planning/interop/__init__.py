"""Other planning libraries, both ways: ``klampt`` (Klampt's CSpace and MotionPlan)."""
