"""FERL for the KHR-3HV in Drake."""
