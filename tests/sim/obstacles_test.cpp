// Obstacles of the simulated field: read from the field CSV, seen by the lidars, and touching one
// is a failure the simulation records.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "engrais/sim/field.hpp"
#include "engrais/sim/lidar.hpp"
#include "engrais/sim/referee.hpp"
#include "engrais/sim/simulation.hpp"

namespace es = engrais::sim;

namespace {

es::Field parse(const std::string& text) {
  std::istringstream in(text);
  return es::parse_field_csv(in, "test.csv");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const es::FieldError& e) {
    return e.what();
  }
  return "";
}

// Two straight rows 1.5 m apart from x = 0 to 6 m, the paper fields' lane 0.
std::string rows(const std::string& extra_columns = "") {
  std::string text;
  for (int i = 0; i <= 20; ++i) {
    const double x = 0.3 * i;
    text += std::to_string(x) + ",-0.75,crop,0.02" + extra_columns + "\n";
    text += std::to_string(x) + ",0.75,crop,0.02" + extra_columns + "\n";
  }
  return text;
}

}  // namespace

TEST(Obstacles, FieldCsvReadsBoxesPostsAndPeopleAndOldFilesStillLoad) {
  const es::Field old = parse("x,y,kind,radius\n" + rows());
  EXPECT_TRUE(old.obstacles.empty());
  EXPECT_EQ(old.plants.size(), 42U);

  const es::Field f = parse("x,y,kind,radius,length,width,vx,vy,t_start,t_end\n" + rows(",,,,,,") +
                            "3.0,0.0,box,0.1,0.4,0.3,,,,\n"
                            "4.0,0.1,post,0.05,,,,,5,20\n"
                            "5.0,-1.0,box,0.15,,,,,,\n"
                            "2.0,-1.2,person,0.06,,,0,0.5,10,14\n");
  ASSERT_EQ(f.obstacles.size(), 4U);
  EXPECT_EQ(f.plants.size(), 42U);  // obstacles are no plants: the rows come from the crops alone
  EXPECT_EQ(f.obstacles[0].kind, es::ObstacleKind::box);
  EXPECT_DOUBLE_EQ(f.obstacles[0].length, 0.4);
  EXPECT_DOUBLE_EQ(f.obstacles[0].width, 0.3);
  EXPECT_EQ(f.obstacles[1].kind, es::ObstacleKind::post);
  EXPECT_DOUBLE_EQ(f.obstacles[1].t_start, 5.0);
  EXPECT_DOUBLE_EQ(f.obstacles[2].length, 0.3);  // a box without a size: twice its radius
  EXPECT_EQ(f.obstacles[3].kind, es::ObstacleKind::person);
  EXPECT_DOUBLE_EQ(f.obstacles[3].vy, 0.5);
  EXPECT_NEAR(f.layout.row_spacing, 1.5, 1e-9);
}

TEST(Obstacles, BadObstacleRowsAreLocatedErrors) {
  const std::string header = "x,y,kind,radius,length,width,vx,vy,t_start,t_end\n";
  EXPECT_NE(error_of(header + rows(",,,,,,") + "1,0,box,0.1,-1,0.2,,,,\n")
                .find("test.csv:44: a box needs a positive length and width"),
            std::string::npos);
  EXPECT_NE(error_of(header + rows(",,,,,,") + "1,0,post,0.1,,,1,0,,\n").find("only a person"),
            std::string::npos);
  EXPECT_NE(
      error_of(header + rows(",,,,,,") + "1,0,person,0.06,,,0,1,5,5\n").find("t_end > t_start"),
      std::string::npos);
  EXPECT_NE(error_of("x,y,kind,radius\n" + rows() + "1,0,tractor,0.1\n")
                .find("expected crop, weed, box, post or person"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,kind,radius,row\n0,-0.75,crop,0.02,0\n0,0.75,crop,0.02,1\n"
                     "1,0,box,0.1,3\n")
                .find("an obstacle has no row"),
            std::string::npos);
}

TEST(Obstacles, WrittenFieldsLoadToTheSameObstacles) {
  es::Field f = parse("x,y,kind,radius,length,width,vx,vy,t_start,t_end\n" + rows(",,,,,,") +
                      "3.0,0.0,box,0.1,0.4,0.3,,,,\n2.0,-1.2,person,0.06,,,0,0.5,10,14\n");
  const auto path = std::filesystem::temp_directory_path() / "engrais_obstacles_roundtrip.csv";
  es::write_field_csv(f, path);
  const es::Field back = es::load_field_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.obstacles.size(), 2U);
  EXPECT_EQ(back.obstacles[1].kind, es::ObstacleKind::person);
  EXPECT_DOUBLE_EQ(back.obstacles[1].t_end, 14.0);
  EXPECT_DOUBLE_EQ(back.obstacles[0].width, 0.3);
  EXPECT_EQ(back.plants.size(), f.plants.size());
}

TEST(Obstacles, APersonIsTwoLegsThatWalkTheScriptedPath) {
  es::Obstacle p;
  p.kind = es::ObstacleKind::person;
  p.x = 2.0, p.y = -1.0, p.radius = 0.06, p.vx = 0.0, p.vy = 0.5, p.t_start = 10, p.t_end = 14;
  const auto before = es::obstacle_shapes({p}, 5.0);
  ASSERT_EQ(before.circles.size(), 2U);
  // Standing, side by side across the walking direction (+y): the legs differ in x.
  EXPECT_NEAR(std::abs(before.circles[0].x - before.circles[1].x), es::kLegSpacing, 1e-9);
  EXPECT_NEAR(0.5 * (before.circles[0].y + before.circles[1].y), -1.0, 1e-9);
  const auto after = es::obstacle_shapes({p}, 20.0);
  EXPECT_NEAR(0.5 * (after.circles[0].y + after.circles[1].y), 1.0, 1e-9);  // 4 s at 0.5 m/s
  const auto walking = es::obstacle_shapes({p}, 10.2);
  EXPECT_GT(std::abs(walking.circles[0].y - walking.circles[1].y), 0.05);  // mid-stride
  // A box carried away at t_end is gone afterwards.
  es::Obstacle box;
  box.kind = es::ObstacleKind::box, box.length = 0.3, box.width = 0.3, box.t_end = 8.0;
  EXPECT_EQ(es::obstacle_shapes({box}, 7.9).boxes.size(), 1U);
  EXPECT_TRUE(es::obstacle_shapes({box}, 8.0).empty());
}

TEST(Obstacles, TheLidarSeesABoxAndItHidesThePlantsBehindIt) {
  es::Field f;
  f.plants = {{3.0, 0.0, es::PlantKind::crop, 0.02}};
  const es::PlantIndex index(f);
  es::LidarParams params = es::front_lidar_params();
  params.noise_sigma = 0.0;
  es::Lidar lidar(params);
  es::LaserScan clear, boxed;
  lidar.scan(index, {}, 0.0, nullptr, clear);
  const std::size_t ahead = 179;  // the beam nearest straight ahead (360 beams over 180 deg)
  EXPECT_NEAR(clear.ranges[ahead], 2.5 - 0.02, 0.01);
  es::ObstacleShapes shapes;
  shapes.boxes.push_back({1.5, 1.9, -0.2, 0.2});  // its near face 1.0 m ahead of the sensor
  shapes.box_owner.push_back(0);
  lidar.scan(index, {}, 0.0, nullptr, boxed, nullptr, &shapes);
  EXPECT_NEAR(boxed.ranges[ahead], 1.0, 1e-3);
  int hits = 0;
  for (const float r : boxed.ranges) hits += std::isfinite(r) && r < 1.5F;
  // 0.4 m across at 1 m: about 22 degrees, 45 beams of 0.5 degrees.
  EXPECT_GT(hits, 40);
  EXPECT_LT(hits, 50);
}

TEST(Obstacles, DrivingIntoABoxIsARecordedFailure) {
  es::Field f = parse("x,y,kind,radius,length,width\n" + rows(",,") + "2.0,0.0,box,0.1,0.3,0.3\n");
  es::Simulation sim(f, {});
  es::Referee referee(f, {});
  referee.observe(sim.time(), sim.pose());
  sim.set_command({0.3, 0.3});
  for (int i = 0; i < 200 * 6; ++i) {  // 6 s at 0.3 m/s: the body end reaches x = 2.35
    sim.step();
    referee.observe(sim.time(), sim.pose());
  }
  const es::Score s = referee.score();
  ASSERT_EQ(s.obstacle_contacts.size(), 1U);
  // Body end (0.55 m ahead of the centre) meets the box's near face at x = 1.85.
  EXPECT_NEAR(s.obstacle_contacts[0].x, 1.85 - 0.55, 0.01);
  EXPECT_FALSE(s.success);
}
