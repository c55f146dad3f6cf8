! The sizing wrappers of module tetmesh: a uniform field, the default field of a cube surface
! given with 1-based ids, hmin/hmax/hgrad through an option set, the .vdb round trip, and
! errors returned through stat.
!
! Usage: sizing_test WORK_DIR   (a writable folder for the .vdb file)
program sizing_test
  use, intrinsic :: iso_c_binding
  use tetmesh
  implicit none

  type(tetmesh_sizing) :: uniform, surface, back
  type(tetmesh_options) :: opts
  real(c_double) :: xyz(3, 8), pts(3, 27), h(27), h_back(27)
  integer(c_int32_t) :: tri(3, 12)
  character(len=1024) :: work
  character(len=:), allocatable :: path
  integer :: ierr, i, j, k

  if (command_argument_count() < 1) call fail("usage: sizing_test WORK_DIR")
  call get_command_argument(1, work)
  xyz = reshape(real([0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0, 0, 2, 2, 0, 2, 2, 2, 2, 0, 2, 2], &
                     c_double), [3, 8])
  tri = reshape([1, 3, 2, 1, 4, 3, 5, 6, 7, 5, 7, 8, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 4, 8, &
                 3, 8, 7, 4, 1, 5, 4, 5, 8], [3, 12])
  do k = 1, 3
    do j = 1, 3
      do i = 1, 3
        pts(:, i + 3 * (j - 1) + 9 * (k - 1)) = real([2 * i - 3, 2 * j - 3, 2 * k - 3], c_double)
      end do
    end do
  end do

  ! ---- uniform ----
  call tetmesh_sizing_create_uniform(uniform, 0.25_c_double)
  call tetmesh_sizing_evaluate(uniform, 27_c_int64_t, pts, h)
  if (any(h /= 0.25_c_double)) call fail("uniform field is not 0.25 everywhere")
  call tetmesh_sizing_write_vdb(uniform, trim(work) // "/uniform.vdb", stat=ierr)
  if (ierr /= TETMESH_ERROR_UNSUPPORTED) call fail("write_vdb of a uniform field not refused")
  call tetmesh_sizing_destroy(uniform)
  call tetmesh_sizing_evaluate(uniform, 27_c_int64_t, pts, h, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("destroyed sizing not refused")
  call tetmesh_sizing_destroy(uniform)  ! a null handle: harmless

  ! ---- surface with parameters, .vdb round trip ----
  call tetmesh_options_create(opts)
  call tetmesh_options_set_real(opts, "hmin", 0.5_c_double)
  call tetmesh_options_set_real(opts, "hmax", 1.5_c_double)
  call tetmesh_sizing_create_surface(surface, 8_c_int64_t, xyz, 12_c_int64_t, tri, opts)
  call tetmesh_sizing_evaluate(surface, 27_c_int64_t, pts, h)
  if (any(h < 0.5_c_double - 1e-6_c_double) .or. any(h > 1.5_c_double + 1e-6_c_double)) &
    call fail("surface field outside [hmin, hmax]")
  path = trim(work) // "/fortran_sizing_cube.vdb"
  call tetmesh_sizing_write_vdb(surface, path)
  call tetmesh_sizing_create_vdb(back, path, opts)
  call tetmesh_sizing_evaluate(back, 27_c_int64_t, pts, h_back)
  if (any(abs(h_back - h) > 1e-6_c_double * h)) call fail("vdb round trip changed the values")
  call tetmesh_sizing_destroy(back)
  call tetmesh_sizing_destroy(surface)
  ! Main-program allocatables are never freed implicitly: LeakSanitizer would report it.
  deallocate(path)

  ! ---- errors through stat ----
  call tetmesh_sizing_create_uniform(uniform, -1.0_c_double, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("h = -1 not refused")
  if (index(tetmesh_last_error(), "h = ") == 0) call fail("message does not name h")
  tri(2, 1) = 9
  call tetmesh_sizing_create_surface(surface, 8_c_int64_t, xyz, 12_c_int64_t, tri, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("node 9 of 8 not refused")
  if (index(tetmesh_last_error(), "triangle 1") == 0) call fail("message does not name triangle 1")
  call tetmesh_sizing_create_vdb(back, trim(work) // "/missing.vdb", stat=ierr)
  if (ierr /= TETMESH_ERROR_IO) call fail("missing .vdb not an IO error")
  if (index(tetmesh_last_error(), "missing.vdb") == 0) call fail("message does not name the file")
  call tetmesh_options_set_real(opts, "hgrad", 0.5_c_double, stat=ierr)
  if (ierr /= TETMESH_ERROR_INVALID_ARGUMENT) call fail("hgrad = 0.5 not refused")
  call tetmesh_options_destroy(opts)

  write (*, '(a)') "sizing_test: ok"

contains

  subroutine fail(msg)
    character(len=*), intent(in) :: msg
    write (*, '(2a)') "sizing_test: FAILED: ", msg
    error stop 1
  end subroutine fail

end program sizing_test
