"""Diagnosis: which physical effect a model lacks, found from measurements."""
