from setuptools import setup

package_name = "swqa_bag"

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
    description="Record ROS 2 topics to rosbag2-compatible MCAP bags, read and replay them, without rosbag2.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "recorder = swqa_bag.recorder_node:main",
        "player = swqa_bag.player_node:main",
        "swqa-bag = swqa_bag.cli:main",
    ]},
)
