from setuptools import setup

package_name = "swqa_link"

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
    description="Link emulation: a relay that delays, loses and reorders one topic.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "link_relay = swqa_link.relay_node:main",
    ]},
)
