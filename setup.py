# catkin_python_setup() reads this (never run it directly): the pure-Python part of the
# `pdt` module, python/pdt, beside the generated pdt.msg and the compiled pdt._core.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["pdt"], package_dir={"": "python"}))
