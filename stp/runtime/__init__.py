"""stp.runtime"""
