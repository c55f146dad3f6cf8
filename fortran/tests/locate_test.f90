! The point location, field transfer, set_nodes and tangled-mesh wrappers of module tetmesh on
! unit cubes of 6 tets built here: 1-based tet ids, the nearest hull point for a point outside,
! exact transfer of a linear field, errors through the optional stat.
program locate_test
  use, intrinsic :: iso_c_binding
  use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
  use tetmesh
  use tetmesh_test_support, only: unit_cube
  implicit none

  type(tetmesh_mesh) :: a, b, tangled
  type(tetmesh_locator) :: loc
  type(tetmesh_quality_stats) :: stats
  real(c_double) :: xyz(3, 8), small(3, 8), pts(3, 3), bary(4, 3), dist(3), rebuilt(3)
  real(c_double) :: src(2, 8), dst(2, 8), cells(1, 6), cells_back(1, 6), moved(3, 8)
  integer(c_int32_t) :: tets(4, 6), tet(3)
  integer(c_int64_t) :: outside
  real(c_double) :: achieved
  integer :: ierr, i, j

  call unit_cube(xyz, tets)
  call tetmesh_create(a, 8_c_int64_t, xyz, 6_c_int64_t, tets)

  ! ---- locate: inside, on a node, outside (nearest hull point (1, 0.5, 0.5) at 1) ----
  pts(:, 1) = [0.3_c_double, 0.6_c_double, 0.2_c_double]
  pts(:, 2) = [1.0_c_double, 1.0_c_double, 0.0_c_double]
  pts(:, 3) = [2.0_c_double, 0.5_c_double, 0.5_c_double]
  call tetmesh_locator_create(a, loc)
  call tetmesh_locate(loc, 3_c_int64_t, pts, tet, bary, dist)
  if (any(tet < 1) .or. any(tet > 6)) call fail("tet ids are not 1-based")
  if (dist(1) /= 0 .or. dist(2) /= 0) call fail("inside points have a distance")
  if (abs(dist(3) - 1) > 1e-12_c_double) call fail("distance of the outside point")
  do i = 1, 3
    rebuilt = 0
    do j = 1, 4
      rebuilt = rebuilt + bary(j, i) * xyz(:, tets(j, tet(i)))
    end do
    if (i < 3 .and. any(abs(rebuilt - pts(:, i)) > 1e-12_c_double)) call fail("bary inside")
    if (i == 3 .and. any(abs(rebuilt - [1.0_c_double, 0.5_c_double, 0.5_c_double]) > 1e-12_c_double)) &
      call fail("bary of the nearest hull point")
  end do
  call tetmesh_locate(loc, 3_c_int64_t, pts, tet)  ! bary and distance are optional
  pts(2, 2) = ieee_value(pts(2, 2), ieee_quiet_nan)
  call tetmesh_locate(loc, 3_c_int64_t, pts, tet, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("a NaN point was accepted")
  if (index(tetmesh_last_error(), "xyz: point 2 component 1") == 0) &
    call fail("message does not name the point: " // tetmesh_last_error())
  call tetmesh_locator_destroy(loc)

  ! ---- transfer onto a smaller cube inside: exact for a linear field ----
  small = 0.25_c_double + 0.5_c_double * xyz
  call tetmesh_create(b, 8_c_int64_t, small, 6_c_int64_t, tets)
  src(1, :) = 1 + 2 * xyz(1, :) - 3 * xyz(2, :) + 0.5_c_double * xyz(3, :)
  src(2, :) = xyz(3, :)
  call tetmesh_transfer_nodal(a, b, src, dst, outside)
  if (outside /= 0) call fail("nodes of the inner cube counted outside")
  if (any(abs(dst(1, :) - (1 + 2 * small(1, :) - 3 * small(2, :) + 0.5_c_double * small(3, :))) &
          > 1e-12_c_double)) call fail("nodal transfer is not exact")
  if (any(abs(dst(2, :) - small(3, :)) > 1e-12_c_double)) call fail("second component")
  call tetmesh_transfer_nodal(a, b, src(:, 1:7), dst, outside, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("a short src was accepted")
  if (index(tetmesh_last_error(), "src_count") == 0) call fail("message lacks src_count")
  cells(1, :) = [(real(i, c_double), i = 1, 6)]
  call tetmesh_transfer_cell(a, b, cells, cells_back)
  if (any(cells_back < 1) .or. any(cells_back > 6)) call fail("cell transfer values")

  ! ---- set_nodes inverts, optimize cannot move hull nodes: a distinct partial status ----
  moved = xyz
  moved(:, 2) = [0.2_c_double, 1.0_c_double, 0.0_c_double]  ! corner 2 across the plane x = y
  call tetmesh_set_nodes(a, 8_c_int64_t, moved)
  call tetmesh_quality(a, stats)
  if (stats%inverted /= 1) call fail("set_nodes: not the one inverted tet")
  call tetmesh_set_nodes(a, 7_c_int64_t, moved, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("set_nodes with 7 nodes accepted")
  call tetmesh_create(tangled, 8_c_int64_t, moved, 6_c_int64_t, tets, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_MESH) call fail("create accepted a mixed orientation")
  call tetmesh_create_flags(tangled, 8_c_int64_t, moved, 6_c_int64_t, tets, TETMESH_ALLOW_INVERTED)
  call tetmesh_quality(tangled, stats)
  if (stats%inverted /= 1) call fail("create_flags: not the one inverted tet")

  ! ---- displace: corner 1 pushed through the far faces, which do not move ----
  call tetmesh_set_nodes(a, 8_c_int64_t, xyz)
  moved = 0
  moved(:, 1) = 2
  call tetmesh_displace(a, 8_c_int64_t, moved, achieved, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("displace through the boundary accepted")
  if (index(tetmesh_last_error(), "would move through") == 0) call fail("displace message")
  moved = 0.1_c_double * xyz  ! the cube grows by 10%: every boundary node moves
  call tetmesh_displace(a, 8_c_int64_t, moved, achieved)
  if (achieved /= 1) call fail("a 10% growth was not applied in full")

  call tetmesh_destroy(tangled)
  call tetmesh_destroy(a)
  call tetmesh_destroy(b)
  write (*, '(a)') "locate_test: ok"

contains

  subroutine fail(msg)
    character(len=*), intent(in) :: msg
    write (*, '(2a)') "locate_test: FAILED: ", msg
    error stop 1
  end subroutine fail

end program locate_test
