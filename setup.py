"""ament_python set-up of taskalloc_ros.

package.xml is the one source of truth for name, version, description, maintainer and
license; this file reads them from it. PYTHON_DEPENDENCIES maps each pip requirement to its
rosdep key (the python3-* exec_depend in package.xml) or None where there is none; the
test suite checks that the two files agree. Exact versions are pinned in
requirements/python-pins.txt (used as pip constraints by `make setup`), not here.
"""
import os
import xml.etree.ElementTree as ET
from glob import glob

from setuptools import find_packages, setup

HERE = os.path.dirname(os.path.abspath(__file__))
_PKG = ET.parse(os.path.join(HERE, 'package.xml')).getroot()


def _text(tag):
    return ' '.join(_PKG.find(tag).text.split())


PACKAGE_NAME = _text('name')
VERSION = _text('version')

# pip name -> rosdep key in package.xml (None: installed from PyPI only).
PYTHON_DEPENDENCIES = {
    'numpy': 'python3-numpy',
    'pyyaml': 'python3-yaml',
    'scipy': 'python3-scipy',
    'matplotlib': 'python3-matplotlib',
    'tqdm': 'python3-tqdm',
    'pillow': 'python3-pil',
    'numba': None,
    'pymoo': None,
    'mcap': None,
    'mcap-ros2-support': None,
}
EXTRAS = {
    # pytest runs the suite (hypothesis: its property tests); ruff and import-linter are the
    # guard rails (`make lint`, test/test_guard_rails.py): no rosdep keys, pip only.
    'test': ['pytest', 'hypothesis', 'ruff', 'import-linter'],
    'ray': ['ray[default]'],
}

NODES = ['simulator', 'controller', 'evolution_manager', 'rule_based_controller']
CONSOLE_SCRIPTS = [f'{n} = {PACKAGE_NAME}.nodes.{n}:main' for n in NODES] + [
    f'taskalloc = {PACKAGE_NAME}.cli:main',
]


def _files(pattern):
    return sorted(glob(os.path.join(HERE, pattern)))


def _rel(paths):
    return [os.path.relpath(p, HERE) for p in paths]


setup(
    name=PACKAGE_NAME,
    version=VERSION,
    description=_text('description'),
    maintainer=_PKG.find('maintainer').text.strip(),
    maintainer_email=_PKG.find('maintainer').get('email'),
    license=_text('license'),
    python_requires='>=3.10',
    packages=find_packages(include=[PACKAGE_NAME, PACKAGE_NAME + '.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE_NAME]),
        ('share/' + PACKAGE_NAME, ['package.xml']),
        ('share/' + PACKAGE_NAME + '/config',
         _rel(_files('config/*.yaml') + _files('config/*.xml'))),
        ('share/' + PACKAGE_NAME + '/launch', _rel(_files('launch/*.py'))),
    ],
    install_requires=sorted(PYTHON_DEPENDENCIES),
    extras_require=EXTRAS,
    zip_safe=False,
    entry_points={'console_scripts': CONSOLE_SCRIPTS},
)
