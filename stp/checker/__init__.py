"""stp.checker"""
