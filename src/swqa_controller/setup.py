from setuptools import setup

package_name = "swqa_controller"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="swqa_sil developers",
    maintainer_email="swqa-sil@example.com",
    description="LQ state feedback plus Beard-Jones filter controller of the SWQA at a fixed rate.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "controller_node = swqa_controller.controller_node:main",
        "trim_controller = swqa_controller.trim_controller:main",
    ]},
)
