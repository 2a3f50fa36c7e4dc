"""Exudyn multibody model of the flexible stern shaft in its water-lubricated bearing.

Exudyn's camelCase API is used only inside this subpackage.
"""
